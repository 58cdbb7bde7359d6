// The `bed shear stress` postprocessor: the shear stress a periodic, force-driven flow puts on
// a grain bed, from the momentum balance of the water above the bed, and its Shields number.
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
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
    const std::string where = "subsection Postprocess / subsection Bed shear stress";
  }

  /**
   * A bed of grains under a flow periodic along the axis of `Flow boundary` (one side of a
   * pair of `Periodic boundaries`) with a rigid lid at `Lid height`, driven by the fluid's
   * `Body force` f (uniform: the mean pressure gradient of the flow). The water between the
   * bed surface z_b and the lid is pushed by f (z_lid - z_b) per unit bed area and held by
   * the bed's shear stress and its own acceleration, so
   *
   *   tau_b = f . e (z_lid - z_b) - rho dq/dt,
   *
   * e the flow axis, q the flow rate through `Flow boundary` per unit width (m^2/s; by
   * continuity the same at every section, the seepage through the bed included), dq/dt from
   * the last output. The bed surface z_b is the top of a bed of uniform density with the
   * grains' mean centre height: z_b = z_0 + 2 mean(z_centre - z_0), z_0 = `Bed bottom`, along
   * -g; without grains z_b = z_0 (a clear-water channel, whose bed shear stress is its wall
   * stress). Columns: bed_level (z_b, m), bed_shear_stress (Pa), shields_number
   * theta = tau_b / ((rho_p - rho) |g| d) with d the grains' mean diameter,
   * friction_velocity u* = sqrt(|tau_b| / rho) (m/s), and bed_flow_rate (q).
   */
  template <int dim>
  class BedShearStress : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Bed shear stress");
      prm.declare_entry("Flow boundary",
                        "",
                        Patterns::Anything(),
                        "A boundary of a periodic pair across the flow (e.g. `xmax`): the "
                        "flow rate q through it and the flow axis.");
      prm.declare_entry("Lid height",
                        "",
                        Patterns::Anything(),
                        "Height (along -g, m) of the rigid lid (`Fluid = slip`) above the bed: "
                        "the top of the water pushed by the body force.");
      declare_bed_bottom(prm);
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Bed shear stress");
      boundary_name           = prm.get("Flow boundary");
      const std::string lid_s = prm.get("Lid height");
      bottom_given            = parse_bed_bottom(prm, where, bottom);
      prm.leave_subsection();
      check_input(!boundary_name.empty(),
                  "The `bed shear stress` postprocessor needs `Flow boundary` in `" + where +
                    "` (a boundary of a periodic pair across the flow).");
      check_input(parse_number(lid_s, lid),
                  "`Lid height` in `" + where + "` must be a height in m (it is '" + lid_s + "').");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      auto *fluid = context.template find<FluidSolver<dim>>();
      check_input(fluid != nullptr,
                  "The `bed shear stress` postprocessor in `List` of `subsection Postprocess` "
                  "needs the fluid: enable `subsection Fluid`, or remove `bed shear stress` "
                  "from `List`.");
      check_input(fluid->constants().has_constant_density,
                  "The `bed shear stress` postprocessor needs a constant fluid density (no "
                  "free surface: the lid is rigid).");
      const auto id = context.boundaries.id(boundary_name, "Flow boundary` in `" + where);
      check_input(context.boundaries.is_periodic(id),
                  "`Flow boundary` in `" + where + "` ('" + boundary_name +
                    "') must be one side of a pair of `Periodic boundaries` in `subsection "
                    "Mesh` (the flow is periodic along it).");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid     = context.template find<FluidSolver<dim>>();
      particles = context.template find<ParticleSystem<dim>>();
      id        = context.boundaries.id(boundary_name, "Flow boundary` in `" + where);
      for (const auto &pair : context.boundaries.periodic)
        if (pair.first == id || pair.second == id)
          axis = pair.direction;
    }

    void
    execute(const SimulationContext<dim> &context) override
    {
      const auto           c  = fluid->constants();
      const double         g  = c.gravity.norm();
      const Tensor<1, dim> up = upward(fluid);
      if (width == 0)
        measure_mesh(context, up);

      // (without grains the bed is the floor: the clear-water check of the balance)
      BedLevel bed;
      bed.level = floor_height();
      if (particles != nullptr)
        bed = bed_level(*particles, up, floor_height(), context.mpi_communicator);
      const double z_b = bed.level, d = bed.mean_diameter;

      const double q = fluid->flow_rates({id})[0] / width;
      const double t = context.time.time;
      Point<dim>   at;
      for (unsigned int k = 0; k < dim; ++k)
        at[k] = centre[k];
      at += (z_b - up * at) * up;
      const double f     = fluid->body_force_at(at, t)[axis];
      const double dq_dt = last_time >= 0 && t > last_time ? (q - last_q) / (t - last_time) : 0.;
      const double tau   = f * (lid - z_b) - c.density * dq_dt;
      const double rho_p = particles != nullptr ? particles->particle_density() : 0.;
      values             = {z_b,
                            tau,
                d > 0 && g > 0 ? tau / ((rho_p - c.density) * g * d) : 0.,
                            std::sqrt(std::abs(tau) / c.density),
                            q};
      last_q             = q;
      last_time          = t;
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("bed_level", values[0]);
      statistics.add("bed_shear_stress", values[1]);
      statistics.add("shields_number", values[2]);
      statistics.add("friction_velocity", values[3]);
      statistics.add("bed_flow_rate", values[4]);
    }

    std::string
    save_state() const override
    {
      std::vector<double> state = values;
      state.push_back(last_q);
      state.push_back(last_time);
      return save_numbers(state);
    }

    void
    load_state(const std::string &text) override
    {
      std::vector<double> state = load_numbers(text);
      if (state.size() != values.size() + 2)
        return;
      last_time = state.back();
      state.pop_back();
      last_q = state.back();
      state.pop_back();
      values = state;
    }

  private:
    double
    floor_height() const
    {
      return bottom_given ? bottom : lowest;
    }

    /** The lowest point of the mesh, its centre and the width of the flow section (its
        area over its extent along `up`: the flow rate per unit width). */
    void
    measure_mesh(const SimulationContext<dim> &context, const Tensor<1, dim> &up)
    {
      double              low = std::numeric_limits<double>::max(), high = -low;
      std::vector<double> lo(dim, low), hi(dim, -low);
      ExactSum            area;
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            for (const auto v : cell->vertex_indices())
              {
                const Point<dim> &x = cell->vertex(v);
                low                 = std::min(low, up * x);
                high                = std::max(high, up * x);
                for (unsigned int k = 0; k < dim; ++k)
                  {
                    lo[k] = std::min(lo[k], x[k]);
                    hi[k] = std::max(hi[k], x[k]);
                  }
              }
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
                area += cell->face(f)->measure();
          }
      std::vector<ExactSum> sums{area};
      ExactSum::reduce(sums, context.mpi_communicator);
      lowest = Utilities::MPI::min(low, context.mpi_communicator);
      high   = Utilities::MPI::max(high, context.mpi_communicator);
      for (unsigned int k = 0; k < dim; ++k)
        centre[k] = 0.5 * (Utilities::MPI::min(lo[k], context.mpi_communicator) +
                           Utilities::MPI::max(hi[k], context.mpi_communicator));
      width = sums[0].value() / (high - lowest);
    }

    std::string           boundary_name;
    types::boundary_id    id           = 0;
    unsigned int          axis         = 0;
    double                lid          = 0;
    bool                  bottom_given = false;
    double                bottom       = 0;
    double                lowest       = 0;
    double                width        = 0;
    std::array<double, 3> centre{{0, 0, 0}};
    FluidSolver<dim>     *fluid     = nullptr;
    ParticleSystem<dim>  *particles = nullptr;
    std::vector<double>   values    = std::vector<double>(5, 0.);
    double                last_q    = 0;
    double                last_time = -1;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::BedShearStress,
                      "bed shear stress",
                      "The shear stress of a periodic, force-driven flow on a grain bed from "
                      "the momentum balance of the water above it, f (z_lid - z_b) - rho dq/dt, "
                      "and its Shields number (bed_level, bed_shear_stress, shields_number, "
                      "friction_velocity, bed_flow_rate; see `subsection Bed shear stress`).")
