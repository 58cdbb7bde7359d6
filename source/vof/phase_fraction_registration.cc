// The phase fraction as a physics of the scene: its partners (the fluid, the coupling's
// fluid fraction), what it gives the coupling (the mixture), and its registration.
#include <deal.II/distributed/tria.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/vof/phase_fraction.h>

#include "phase_fraction_data.h"
#include <limits>
#include <string>

namespace vofdem
{
  template <int dim>
  void
  PhaseFraction<dim>::connect()
  {
    auto &d   = *data;
    d.coupled = context.template find<FluidFractionSource<dim>>();
    check_input(d.coupled == nullptr || (d.constant_void_fraction && d.void_fraction_value == 1),
                "`subsection Void fraction` in `" + where +
                  "` is given, but `subsection Coupling` computes alpha_f from the grains: "
                  "remove `subsection Void fraction` from `" +
                  where + "` (or disable the coupling).");
    // An inflow whose water reaches the top of the domain where the scene starts with air
    // (a level above the domain, `z < 0.4 ? 1 : 0` in a 0.342 m channel, say): no air can
    // come in above it, so the free surface it was meant to hold is not there. A scene
    // full of water (no free surface at the inflow) may fill it. The coarse mesh is on
    // every rank.
    {
      constexpr unsigned int up  = dim - 1;
      double                 top = -std::numeric_limits<double>::max();
      for (const auto &cell : context.triangulation.cell_iterators_on_level(0))
        for (const unsigned int v : cell->vertex_indices())
          top = std::max(top, cell->vertex(v)[up]);
      for (const auto &[id, kind] : d.boundary_kind)
        {
          if (kind != FaceKind::fixed)
            continue;
          auto &alpha = *d.boundary_alpha.at(id);
          alpha.set_time(0);
          // (an inflow that spans a height, not a lid at the top)
          bool   water_at_top = false;
          double lowest       = top;
          for (const auto &cell : context.triangulation.cell_iterators_on_level(0))
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
                for (const unsigned int v : cell->face(f)->vertex_indices())
                  {
                    const auto x = cell->face(f)->vertex(v);
                    lowest       = std::min(lowest, x[up]);
                    // water coming in where the scene starts with air
                    if (std::abs(x[up] - top) < 1e-9 * std::max(1., std::abs(top)))
                      water_at_top =
                        water_at_top || (alpha.value(x) >= 0.5 &&
                                         (d.initial == nullptr || d.initial->value(x) < 0.5));
                  }
          water_at_top = water_at_top && top - lowest > 1e-9 * std::max(1., std::abs(top));
          const std::string &name = context.boundaries.names.at(id);
          check_input(!water_at_top,
                      "The water at the inflow '" + name +
                        "' reaches the top of the domain (its `Function expression` in "
                        "`subsection Boundary conditions / subsection " +
                        name +
                        " / subsection Phase fraction` is water at the boundary's highest "
                        "point, the domain's top at " +
                        std::to_string(top) +
                        "): the inlet level is at or above the domain, and no air enters "
                        "above it. Lower the level below the top, or raise the domain "
                        "(`Channel height` of the weir mesh).");
        }
    }
    if (auto *fluid = context.template find<FluidSolver<dim>>())
      {
        check_input(!d.use_fluid || fluid->constants().unit_void_fraction,
                    "`subsection Void fraction` in `subsection Fluid` prescribes alpha_f, "
                    "which the phase fraction of `" +
                      where +
                      "` does not see: remove it (alpha_f of grains comes from "
                      "`subsection Coupling`).");
        attach_fluid(*fluid);
      }
  }



  template <int dim>
  const std::vector<double> &
  PhaseFraction<dim>::cell_phase_fraction() const
  {
    return data->alpha;
  }



  template <int dim>
  typename MixtureSource<dim>::Phases
  PhaseFraction<dim>::phases() const
  {
    typename MixtureSource<dim>::Phases p;
    p.rho_water = data->rho_water;
    p.rho_air   = data->rho_air;
    p.mu_water  = data->mu_water;
    p.mu_air    = data->mu_air;
    return p;
  }



  template void
  PhaseFraction<2>::connect();
  template const std::vector<double> &
  PhaseFraction<2>::cell_phase_fraction() const;
  template typename MixtureSource<2>::Phases
  PhaseFraction<2>::phases() const;
  template void
  PhaseFraction<3>::connect();
  template const std::vector<double> &
  PhaseFraction<3>::cell_phase_fraction() const;
  template typename MixtureSource<3>::Phases
  PhaseFraction<3>::phases() const;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::PhaseFraction, "phase fraction", 30)
