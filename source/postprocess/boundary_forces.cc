// The `forces` postprocessor: the fluid's force on a boundary and its drag and lift coefficients.
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Forces";
  }

  /**
   * force_x, force_y(, force_z) on `Boundary`, and c_D, c_L = 2 F_x,y / (rho_ref U^2 L). The
   * fluid measures the force after each solve, on the mesh and with the coefficients of
   * that step (FluidSolver::measure_force()); this reads the last one.
   */
  template <int dim>
  class BoundaryForces : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Forces");
      prm.declare_entry("Boundary",
                        "",
                        Patterns::Anything(),
                        "Name of the boundary whose force is written (force_x, force_y(, "
                        "force_z), drag_coefficient, lift_coefficient). The force is the weak "
                        "residual tested with the boundary's shape functions (a volume "
                        "integral, accurate to the solution's order), after each fluid solve.");
      prm.declare_entry("Reference velocity",
                        "1",
                        Patterns::Double(0),
                        "U of c = 2 F / (rho_ref U^2 L).");
      prm.declare_entry("Reference length",
                        "1",
                        Patterns::Double(0),
                        "L of c = 2 F / (rho_ref U^2 L): a length in 2D, an area in 3D.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Forces");
      boundary_name = trim(prm.get("Boundary"));
      velocity      = get_positive(prm, "Reference velocity", where);
      length        = get_positive(prm, "Reference length", where);
      prm.leave_subsection();
      check_input(!boundary_name.empty(),
                  "The `forces` postprocessor in `List` of `subsection Postprocess` needs "
                  "`Boundary` in `" +
                    where + "`: the name of the boundary whose force is written.");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      const auto *fluid = context.template find<FluidSolver<dim>>();
      check_input(fluid != nullptr,
                  "The `forces` postprocessor in `List` of `subsection Postprocess` needs the "
                  "fluid: set `Enabled = true` in `subsection Fluid`, or remove `forces` "
                  "from `List`.");
      context.boundaries.id(boundary_name, "Boundary` in `" + where);
      check_input(fluid->constants().reference_density > 0,
                  "The force coefficients of `" + where +
                    "` divide by `Reference density`, which is 0: set it > 0 in `subsection "
                    "Fluid`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid = context.template find<FluidSolver<dim>>();
      fluid->measure_force(context.boundaries.id(boundary_name, "Boundary` in `" + where), where);
      reference_density = fluid->constants().reference_density;
    }

    void
    execute(const SimulationContext<dim> &) override
    {
      force = fluid->boundary_force();
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      const char *axis = "xyz";
      for (unsigned int d = 0; d < dim; ++d)
        statistics.add(std::string("force_") + axis[d], force[d]);
      const double scale = 2. / (reference_density * velocity * velocity * length);
      statistics.add("drag_coefficient", scale * force[0]);
      statistics.add("lift_coefficient", scale * force[1]);
    }

    std::string
    save_state() const override
    {
      std::vector<double> values(dim);
      for (unsigned int d = 0; d < dim; ++d)
        values[d] = force[d];
      return save_numbers(values);
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> values = load_numbers(state);
      for (unsigned int d = 0; d < dim && d < values.size(); ++d)
        force[d] = values[d];
    }

  private:
    std::string       boundary_name;
    double            velocity = 1, length = 1, reference_density = 0;
    FluidSolver<dim> *fluid = nullptr;
    Tensor<1, dim>    force;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::BoundaryForces,
                      "forces",
                      "The fluid's force on a boundary (force_x, force_y(, force_z)) and its "
                      "drag and lift coefficients (see `subsection Forces`).")
