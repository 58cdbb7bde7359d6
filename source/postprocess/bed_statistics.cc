// The `bed statistics` postprocessor: the height and void fraction of a grain bed, and of a
// slab inside it with its pressure gradient.
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>

#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/coupling/void_fraction.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include "bed_level.h"
#include <cmath>
#include <cstdlib>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Bed statistics";
  }

  /**
   * A bed in a column (the coupling's VoidFraction::bed_column()): bed_height, twice the
   * mean height of the grain centres above `Bed bottom` (the top of a bed of uniform
   * density), and bed_void_fraction = 1 - (grain volume) / (cross-section x bed_height);
   * with `Measurement slab` the slab's slab_void_fraction and, with the fluid,
   * slab_pressure_gradient = the mean of -d(p*)/dz over it.
   */
  template <int dim>
  class BedStatistics : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Bed statistics");
      declare_bed_bottom(prm);
      prm.declare_entry("Measurement slab",
                        "",
                        Patterns::Anything(),
                        "Two heights 'z1, z2' (along -g, m) of a slab inside a bed, like the "
                        "pressure taps of an experiment: slab_void_fraction = 1 - (volume of "
                        "the grains whose centres lie in it) / (slab volume), and, with the "
                        "fluid, slab_pressure_gradient = the mean of -dp*/dz over it (Pa/m). "
                        "Empty for none.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Bed statistics");
      slab = get_double_list(prm, "Measurement slab");
      check_input(slab.empty() || (slab.size() == 2 && slab[0] < slab[1]),
                  "`Measurement slab` in `" + where +
                    "` needs two heights 'z1, z2' with z1 < z2 (it is '" +
                    prm.get("Measurement slab") + "').");
      bottom_given = parse_bed_bottom(prm, where, floor);
      prm.leave_subsection();
      values.assign(slab.empty() ? 2 : 4, 0.);
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<VoidFraction<dim>>() != nullptr,
                  "The `bed statistics` postprocessor in `List` of `subsection Postprocess` "
                  "needs the grains coupled to the fluid: set `Enabled = true` in `subsection "
                  "Coupling`, or remove `bed statistics` from `List`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      coupling  = context.template find<VoidFraction<dim>>();
      particles = context.template find<ParticleSystem<dim>>();
      fluid     = context.template find<FluidSolver<dim>>();
    }

    void
    execute(const SimulationContext<dim> &context) override;

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("bed_height", values[0]);
      statistics.add("bed_void_fraction", values[1]);
      if (!slab.empty())
        {
          statistics.add("slab_void_fraction", values[2]);
          if (fluid != nullptr)
            statistics.add("slab_pressure_gradient", values[3]);
        }
    }

    std::string
    save_state() const override
    {
      return save_numbers(values);
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> v = load_numbers(state);
      if (v.size() == values.size())
        values = v;
    }

  private:
    std::vector<double>  slab; // z1, z2 or empty
    bool                 bottom_given = false;
    double               floor        = 0;
    VoidFraction<dim>   *coupling     = nullptr;
    ParticleSystem<dim> *particles    = nullptr;
    FluidSolver<dim>    *fluid        = nullptr;
    /** bed_height, bed_void_fraction, and with the slab its void fraction and pressure
        gradient. */
    std::vector<double> values;
  };



  template <int dim>
  void
  BedStatistics<dim>::execute(const SimulationContext<dim> &context)
  {
    const auto           column = coupling->bed_column();
    const Tensor<1, dim> up     = column.up;
    const double         bottom = bottom_given ? floor : column.bottom;
    const unsigned int   slot   = particles->diameter_slot();
    // the grains' volume and the sum of their heights above the bed bottom
    std::vector<ExactSum> sums(2);
    for (const auto &particle : particles->handler())
      {
        const double dp = particle.get_properties()[slot];
        sums[0] += grain::coupled_volume<dim>(dp);
        sums[1] += up * particle.get_location() - bottom;
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double grains   = sums[0].value();
    const double n_grains = particles->handler().n_global_particles();
    // A bed of uniform density from the bottom to H has its grain centres at H/2 on average.
    const double height = n_grains > 0 ? 2 * sums[1].value() / n_grains : 0.;
    values[0]           = height;
    values[1]           = height > 0 ? 1 - grains / (column.cross_section * height) : 1.;
    if (slab.empty())
      return;

    // The slab: the grains whose centres lie in it, its volume and, with the fluid, the
    // integral of -dp*/dz (from the quadrature points inside it: exact when z1 and z2 lie
    // on cell faces).
    std::vector<ExactSum> in_slab(3);
    for (const auto &particle : particles->handler())
      {
        const double z = up * particle.get_location();
        if (z >= slab[0] && z < slab[1])
          {
            const double dp = particle.get_properties()[slot];
            in_slab[0] += grain::coupled_volume<dim>(dp);
          }
      }
    if (fluid != nullptr)
      {
        const auto                      &fluid_dofs = fluid->get_dof_handler();
        const QGauss<dim>                q(fluid_dofs.get_fe().degree + 1);
        FEValues<dim>                    fv(context.mapping,
                         fluid_dofs.get_fe(),
                         q,
                         update_gradients | update_quadrature_points | update_JxW_values);
        std::vector<Tensor<1, dim>>      grad_p(q.size());
        const FEValuesExtractors::Scalar pressure(dim);
        for (const auto &cell : fluid_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fv.reinit(cell);
              fv[pressure].get_function_gradients(fluid->get_solution(), grad_p);
              for (unsigned int k = 0; k < q.size(); ++k)
                {
                  const double z = up * fv.quadrature_point(k);
                  if (z >= slab[0] && z <= slab[1])
                    {
                      in_slab[1] += fv.JxW(k);
                      in_slab[2] += -(up * grad_p[k]) * fv.JxW(k);
                    }
                }
            }
      }
    ExactSum::reduce(in_slab, context.mpi_communicator);
    const double volume =
      fluid != nullptr ? in_slab[1].value() : column.cross_section * (slab[1] - slab[0]);
    values[2] = 1 - in_slab[0].value() / volume;
    values[3] = fluid != nullptr ? in_slab[2].value() / volume : 0.;
  }
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::BedStatistics,
                      "bed statistics",
                      "The height and void fraction of a grain bed in a column (bed_height, "
                      "bed_void_fraction) and of a slab inside it with its pressure gradient "
                      "(slab_void_fraction, slab_pressure_gradient; see `subsection Bed "
                      "statistics`).")
