// The `wall friction` postprocessor: the wall shear stress of a fully developed channel flow,
// its friction velocity, friction coefficient and friction Reynolds number.
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/fluid/phase_fields.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include <algorithm>
#include <cmath>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Wall friction";
  }

  /**
   * A channel flow, fully developed along e, the outward normal of `Flow boundary` (a
   * section across the flow, e.g. one side of a periodic pair): the mean shear stress on
   * `Wall boundary`, tau_w = |F . e| / A_w, F the fluid's force on the wall as the `forces`
   * postprocessor measures it (the weak momentum residual, FluidSolver::measure_force(), so
   * exact for a flow in the velocity space), A_w its area; the bulk velocity
   * U_b = Q / A_f, Q the flow rate through `Flow boundary` and A_f its area (areas per unit
   * depth in 2D, with the fluid's mapping, summed over the ranks). With the fluid's constant
   * rho and nu = mu / rho and delta = `Half height`: u_tau = sqrt(tau_w / rho),
   * C_f = tau_w / (rho U_b^2 / 2) (0 while U_b = 0, e.g. at the first state) and
   * Re_tau = u_tau delta / nu.
   *
   * The fluid measures the force on one boundary: `forces` in the same `List` must measure
   * it on the same wall (InputError otherwise).
   */
  template <int dim>
  class WallFriction : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Wall friction");
      prm.declare_entry("Wall boundary",
                        "",
                        Patterns::Anything(),
                        "Name of the wall (`Fluid = no-slip`) whose mean shear stress is "
                        "written: wall_shear_stress tau_w = |F . e| / A_w (Pa), F the fluid's "
                        "force on it (the weak residual, as `forces` measures it), e the flow "
                        "direction (the outward normal of `Flow boundary`), A_w its area (per "
                        "unit depth in 2D). In a channel between two walls, one of them (the "
                        "other carries the same stress).");
      prm.declare_entry("Flow boundary",
                        "",
                        Patterns::Anything(),
                        "Name of a flat boundary across the flow, e.g. `xmax` of the periodic "
                        "pair `xmin:xmax`: its outward normal is the flow direction e, and the "
                        "flow rate Q through it gives bulk_velocity U_b = Q / A_f (m/s), A_f "
                        "its area: positive for a flow out through it, so name the downstream "
                        "side.");
      prm.declare_entry("Half height",
                        "",
                        Patterns::Anything(),
                        "delta (m, > 0) of friction_reynolds_number Re_tau = u_tau delta / nu: "
                        "the half height of a channel between two walls, or the depth of an "
                        "open channel (a wall below a slip lid).");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      // (in `subsection Postprocess`)
      prm.enter_subsection("Wall friction");
      wall_name                    = trim(prm.get("Wall boundary"));
      flow_name                    = trim(prm.get("Flow boundary"));
      const std::string half_text  = prm.get("Half height");
      const bool        has_number = parse_number(half_text, half_height);
      prm.leave_subsection();
      check_input(!wall_name.empty(),
                  "The `wall friction` postprocessor in `List` of `subsection Postprocess` "
                  "needs `Wall boundary` in `" +
                    where + "`: the name of the wall whose shear stress is written.");
      check_input(!flow_name.empty(),
                  "The `wall friction` postprocessor in `List` of `subsection Postprocess` "
                  "needs `Flow boundary` in `" +
                    where + "`: the name of a boundary across the flow (e.g. `xmax`).");
      check_input(wall_name != flow_name,
                  "`Wall boundary` and `Flow boundary` in `" + where + "` are both '" + wall_name +
                    "': the wall lies along the flow and the flow boundary across it; name "
                    "two boundaries.");
      check_input(has_number && half_height > 0,
                  "`Half height` in `" + where +
                    "` must be a length > 0 in m (the channel's half height, or the open "
                    "channel's depth); it is '" +
                    trim(half_text) + "'.");

      // The fluid measures the force on one boundary (the last measure_force() wins): a
      // `forces` postprocessor beside this one must want the same.
      const auto list = split_and_trim(prm.get("List"), ',');
      if (std::find(list.begin(), list.end(), "forces") != list.end())
        {
          prm.enter_subsection("Forces");
          const std::string forces_boundary = trim(prm.get("Boundary"));
          prm.leave_subsection();
          check_input(forces_boundary == wall_name,
                      "The `forces` and `wall friction` postprocessors in `List` of "
                      "`subsection Postprocess` both measure the fluid's force on a boundary, "
                      "and the fluid measures it on one boundary only: `Boundary` in "
                      "`subsection Postprocess / subsection Forces` ('" +
                        forces_boundary + "') and `Wall boundary` in `" + where + "` ('" +
                        wall_name +
                        "') must name the same boundary, or remove one of them "
                        "from `List`.");
        }
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      const auto *fluid = context.template find<FluidSolver<dim>>();
      check_input(fluid != nullptr,
                  "The `wall friction` postprocessor in `List` of `subsection Postprocess` "
                  "needs the fluid: set `Enabled = true` in `subsection Fluid`, or remove "
                  "`wall friction` from `List`.");
      context.boundaries.id(wall_name, "Wall boundary` in `" + where);
      context.boundaries.id(flow_name, "Flow boundary` in `" + where);
      const auto c = fluid->constants();
      check_input(c.has_constant_density && c.has_constant_viscosity,
                  "The `wall friction` postprocessor (`" + where +
                    "`) needs a constant `Density` and `Viscosity` in `subsection Fluid` (a "
                    "number in each `Function expression`): u_tau, C_f and Re_tau are of one "
                    "fluid.");
      check_input(context.template find<MixtureSource<dim>>() == nullptr,
                  "The `wall friction` postprocessor (`" + where +
                    "`) needs one fluid of constant density and viscosity, and the VOF's "
                    "mixture replaces those of `subsection Fluid`: disable `subsection VOF`, "
                    "or remove `wall friction` from `List`.");
      check_input(c.density > 0 && c.viscosity > 0,
                  "The `wall friction` postprocessor (`" + where +
                    "`) divides by the fluid's `Density` and `Viscosity` (`subsection "
                    "Fluid`): set both > 0.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid   = context.template find<FluidSolver<dim>>();
      wall_id = context.boundaries.id(wall_name, "Wall boundary` in `" + where);
      flow_id = context.boundaries.id(flow_name, "Flow boundary` in `" + where);
      fluid->measure_force(wall_id, where);
      const auto c = fluid->constants();
      density      = c.density;
      viscosity    = c.viscosity;
    }

    void
    execute(const SimulationContext<dim> &context) override
    {
      // The areas and the flow direction of the present mesh (adaptivity may change it).
      const DoFHandler<dim> &dof_handler = fluid->get_dof_handler();
      const QGauss<dim - 1>  quadrature(dof_handler.get_fe().degree + 1);
      FEFaceValues<dim>      face_values(context.mapping,
                                    dof_handler.get_fe(),
                                    quadrature,
                                    update_JxW_values | update_normal_vectors);
      std::vector<ExactSum>  sums(2 + dim); // A_w, A_f, int n dA over the flow boundary
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() && cell->at_boundary())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() && (cell->face(f)->boundary_id() == wall_id ||
                                                 cell->face(f)->boundary_id() == flow_id))
              {
                face_values.reinit(cell, f);
                const bool wall = cell->face(f)->boundary_id() == wall_id;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  {
                    sums[wall ? 0 : 1] += face_values.JxW(q);
                    if (!wall)
                      for (unsigned int d = 0; d < dim; ++d)
                        sums[2 + d] += face_values.normal_vector(q)[d] * face_values.JxW(q);
                  }
              }
      ExactSum::reduce(sums, context.mpi_communicator);
      const double   wall_area = sums[0].value(), flow_area = sums[1].value();
      Tensor<1, dim> direction;
      for (unsigned int d = 0; d < dim; ++d)
        direction[d] = sums[2 + d].value();
      // (|int n dA| = A_f for a flat boundary only)
      check_input(flow_area > 0 && direction.norm() > (1 - 1e-9) * flow_area,
                  "`Flow boundary` in `" + where + "` ('" + flow_name +
                    "') must be a flat section across the flow: its normal is the flow "
                    "direction.");
      direction /= direction.norm();

      const double q    = fluid->flow_rates({flow_id})[0];
      tau_w             = std::abs(fluid->boundary_force() * direction) / wall_area;
      bulk_velocity     = q / flow_area;
      friction_velocity = std::sqrt(tau_w / density);
      friction_coefficient =
        bulk_velocity != 0 ? tau_w / (0.5 * density * bulk_velocity * bulk_velocity) : 0.;
      friction_reynolds_number = friction_velocity * half_height * density / viscosity;
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("wall_shear_stress", tau_w);
      statistics.add("bulk_velocity", bulk_velocity);
      statistics.add("friction_velocity", friction_velocity);
      statistics.add("friction_coefficient", friction_coefficient);
      statistics.add("friction_reynolds_number", friction_reynolds_number);
    }

    std::string
    save_state() const override
    {
      return save_numbers(
        {tau_w, bulk_velocity, friction_velocity, friction_coefficient, friction_reynolds_number});
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> v = load_numbers(state);
      if (v.size() == 5)
        {
          tau_w                    = v[0];
          bulk_velocity            = v[1];
          friction_velocity        = v[2];
          friction_coefficient     = v[3];
          friction_reynolds_number = v[4];
        }
    }

  private:
    std::string        wall_name, flow_name;
    double             half_height = 0, density = 0, viscosity = 0;
    types::boundary_id wall_id = 0, flow_id = 0;
    FluidSolver<dim>  *fluid = nullptr;
    double tau_w = 0, bulk_velocity = 0, friction_velocity = 0, friction_coefficient = 0,
           friction_reynolds_number = 0;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::WallFriction,
                      "wall friction",
                      "A fully developed channel flow: the mean shear stress tau_w of a wall "
                      "(wall_shear_stress), the bulk velocity U_b (bulk_velocity), "
                      "friction_velocity u_tau = sqrt(tau_w / rho), friction_coefficient "
                      "C_f = tau_w / (rho U_b^2 / 2) (0 while U_b = 0) and "
                      "friction_reynolds_number Re_tau = u_tau delta / nu, with the constant "
                      "rho and nu of `subsection Fluid` (see `subsection Wall friction`).")
