// VoidFraction<dim>: the entries of `subsection Coupling`, declared and parsed (kernel,
// filter length, the force models of `Forces`).

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>

#include "void_fraction_data.h"
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  template <int dim>
  void
  VoidFraction<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Couple the grains to the fluid mesh (needs `subsection DEM`): the void "
                      "fraction alpha_f from the grains (doc/models.md).");
    prm.declare_entry("Filter length",
                      "0",
                      Patterns::Double(0.),
                      "Radius L of the kernel that spreads a grain's volume (m); 0: 2.5 times "
                      "the largest grain diameter. At most the smallest cell.");
    prm.declare_entry("Minimum void fraction",
                      "0.35",
                      Patterns::Double(0., 1.),
                      "alpha_min in (0, 1): the fluid and the forces see max(alpha_f, alpha_min).");
    prm.declare_entry("Drag model",
                      "koch-hill",
                      Patterns::Selection(DragModelRegistry<dim>::instance().pattern()),
                      "Drag on each grain (doc/models.md): " +
                        DragModelRegistry<dim>::instance().documentation());
    const std::string lift = LiftModelRegistry<dim>::instance().pattern();
    prm.declare_entry("Lift model",
                      "none",
                      Patterns::Selection(lift.empty() ? "none" : "none|" + lift),
                      "Lift on each grain (doc/models.md): `none`, or " +
                        LiftModelRegistry<dim>::instance().documentation());
    prm.declare_entry("Forces",
                      "pressure gradient, viscous",
                      Patterns::MultipleSelection(GrainForceRegistry<dim>::instance().pattern()),
                      "The fluid's forces on each grain besides drag and lift, summed in a "
                      "fixed order whatever the order of the list (doc/models.md): " +
                        GrainForceRegistry<dim>::instance().documentation());
    // each model's own subsection
    DragModelRegistry<dim>::instance().declare_all_parameters(prm);
    LiftModelRegistry<dim>::instance().declare_all_parameters(prm);
    GrainForceRegistry<dim>::instance().declare_all_parameters(prm);
    prm.declare_entry("Two-way",
                      "true",
                      Patterns::Bool(),
                      "Put the drag's reaction into the fluid (implicit K_pf (u_f - <u_p>)).");
    prm.declare_entry("Coupling interval",
                      "1",
                      Patterns::Integer(1),
                      "DEM sub-steps per fluid step: the simulation's step is at most `Time "
                      "step` of `subsection DEM` times this; the fluid force on the grains is "
                      "held over the sub-steps.");
    prm.declare_entry("Fluid velocity at grains",
                      "filtered",
                      Patterns::Selection("filtered|interpolated"),
                      "The fluid velocity u_f in a grain's drag: `filtered` the FE velocity "
                      "projected onto the void fraction's Q1 field and averaged with the "
                      "grain's kernel (the same weights that spread its volume and its "
                      "exchange, so the exchange the fluid feels is exactly minus the drag); "
                      "`interpolated` its value at the grain's centre.");
    prm.declare_entry("Fluid forces in sub-steps",
                      "held",
                      Patterns::Selection("held|updated"),
                      "`held`: the fluid force of the last coupling update acts unchanged in "
                      "every DEM sub-step; `updated`: the drag is recomputed in every "
                      "sub-step from the grain's velocity then, gamma (u_f - u_p(t)), with "
                      "gamma and u_f of the last update (stable for longer `Coupling "
                      "interval`s).");
    prm.declare_entry("Cell size factor",
                      "3",
                      Patterns::Double(0.),
                      "The unresolved assumption: every cell must be at least this many "
                      "largest grain diameters wide.");
    prm.leave_subsection();
  }



  template <int dim>
  void
  VoidFraction<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    data->filter_length = prm.get_double("Filter length");
    data->alpha_min     = prm.get_double("Minimum void fraction");
    data->cell_factor   = prm.get_double("Cell size factor");
    data->two_way       = prm.get_bool("Two-way");
    data->filtered      = prm.get("Fluid velocity at grains") == "filtered";
    {
      // The force models, each parsing its own subsection (inside this one).
      auto &forces = data->forces;
      forces.clear();
      forces.push_back(
        DragModelRegistry<dim>::instance().create(prm.get("Drag model"), "Drag model"));
      if (prm.get("Lift model") != "none")
        forces.push_back(
          LiftModelRegistry<dim>::instance().create(prm.get("Lift model"), "Lift model"));
      const auto chosen = Utilities::split_string_list(prm.get("Forces"));
      for (const auto &name : GrainForceRegistry<dim>::instance().names())
        if (std::find(chosen.begin(), chosen.end(), name) != chosen.end())
          forces.push_back(GrainForceRegistry<dim>::instance().create(name, "Forces"));
      data->needs = GrainForceNeeds();
      for (auto &f : forces)
        {
          f->parse_parameters(prm);
          f->set_slots(data->added_mass_slot, data->previous_velocity_slot);
          data->needs.pressure_gradient |= f->needs().pressure_gradient;
          data->needs.stress_divergence |= f->needs().stress_divergence;
        }
    }
    data->updated           = prm.get("Fluid forces in sub-steps") == "updated";
    data->coupling_interval = prm.get_integer("Coupling interval");
    prm.leave_subsection();
    check_input(data->alpha_min > 0 && data->alpha_min < 1,
                "`Minimum void fraction` in `" + where + "` must lie in (0, 1).");
  }



  template void
  VoidFraction<2>::declare_parameters(ParameterHandler &);
  template void
  VoidFraction<3>::declare_parameters(ParameterHandler &);
  template void
  VoidFraction<2>::parse_parameters(ParameterHandler &);
  template void
  VoidFraction<3>::parse_parameters(ParameterHandler &);
} // namespace vofdem
