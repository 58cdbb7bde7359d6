// The `bedload` postprocessor: the volume of grains a periodic bed carries per unit width and
// time along the flow.
#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include "bed_level.h"
#include <cmath>
#include <limits>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Bedload";
  }

  /**
   * In a bed periodic along the axis e of `Flow boundary` (grains and fluid), the bedload
   * rate is the grains' volume flux per unit width, q_s = sum_p V_p u_p . e / A, A the bed's
   * area (the mesh's volume over its extent along -g): the volume crossing a section per
   * unit width and time, averaged over the period. Columns: bedload_rate (q_s, m^2/s) and,
   * with the fluid, bedload_number q* = q_s / sqrt((s - 1) |g| d^3), s = rho_p / rho, d the
   * grains' mean diameter (Meyer-Peter-Mueller: q* = 8 (theta - 0.047)^1.5).
   */
  template <int dim>
  class Bedload : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Bedload");
      prm.declare_entry("Flow boundary",
                        "",
                        Patterns::Anything(),
                        "A boundary of a periodic pair across the flow (e.g. `xmax`): the "
                        "flow axis.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Bedload");
      boundary_name = prm.get("Flow boundary");
      prm.leave_subsection();
      check_input(!boundary_name.empty(),
                  "The `bedload` postprocessor needs `Flow boundary` in `" + where +
                    "` (a boundary of a periodic pair across the flow).");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<ParticleSystem<dim>>() != nullptr,
                  "The `bedload` postprocessor in `List` of `subsection Postprocess` needs "
                  "grains: enable `subsection Particles`, or remove `bedload` from `List`.");
      const auto id = context.boundaries.id(boundary_name, "Flow boundary` in `" + where);
      check_input(context.boundaries.is_periodic(id),
                  "`Flow boundary` in `" + where + "` ('" + boundary_name +
                    "') must be one side of a pair of `Periodic boundaries` in `subsection "
                    "Mesh`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      particles     = context.template find<ParticleSystem<dim>>();
      fluid         = context.template find<FluidSolver<dim>>();
      const auto id = context.boundaries.id(boundary_name, "Flow boundary` in `" + where);
      for (const auto &pair : context.boundaries.periodic)
        if (pair.first == id || pair.second == id)
          axis = pair.direction;
    }

    void
    execute(const SimulationContext<dim> &context) override
    {
      double g = 0, rho = 0;
      if (fluid != nullptr)
        {
          g   = fluid->constants().gravity.norm();
          rho = fluid->constants().density;
        }
      if (area == 0)
        {
          // the bed's area: the mesh's volume over its extent along up
          const Tensor<1, dim> up = upward(fluid);
          ExactSum             volume;
          for (const auto &cell : context.triangulation.active_cell_iterators())
            if (cell->is_locally_owned())
              volume += cell->measure();
          std::vector<ExactSum> sums{volume};
          ExactSum::reduce(sums, context.mpi_communicator);
          const double low  = lowest_height(context.triangulation, up, context.mpi_communicator);
          const double high = -lowest_height(context.triangulation, -up, context.mpi_communicator);
          area              = sums[0].value() / (high - low);
        }
      const unsigned int    velocity = particles->velocity_slot();
      const unsigned int    diameter = particles->diameter_slot();
      std::vector<ExactSum> sums(2); // V_p u_p . e, d
      for (const auto &particle : particles->handler())
        {
          const auto   props = particle.get_properties();
          const double d     = props[diameter];
          sums[0] += grain::coupled_volume<dim>(d) * props[velocity + axis];
          sums[1] += d;
        }
      ExactSum::reduce(sums, context.mpi_communicator);
      const double n      = particles->handler().n_global_particles();
      const double q      = sums[0].value() / area;
      const double d_mean = n > 0 ? sums[1].value() / n : 0.;
      const double s      = rho > 0 ? particles->particle_density() / rho : 0.;
      const double scale  = s > 1 && g > 0 ? std::sqrt((s - 1) * g * std::pow(d_mean, 3)) : 0.;
      values              = {q, scale > 0 ? q / scale : 0.};
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("bedload_rate", values[0]);
      if (fluid != nullptr)
        statistics.add("bedload_number", values[1]);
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
    std::string          boundary_name;
    unsigned int         axis      = 0;
    double               area      = 0;
    ParticleSystem<dim> *particles = nullptr;
    FluidSolver<dim>    *fluid     = nullptr;
    std::vector<double>  values    = std::vector<double>(2, 0.);
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::Bedload,
                      "bedload",
                      "The grains' volume flux per unit width along a periodic bed, "
                      "bedload_rate (m^2/s), and its Einstein number bedload_number (see "
                      "`subsection Bedload`).")
