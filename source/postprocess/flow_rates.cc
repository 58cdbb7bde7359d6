// The `flow rates` postprocessor: the fluid's volume flux through boundaries.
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
    const std::string where = "subsection Postprocess / subsection Flow rates";
  }

  /** flow_rate_<name> = int alpha_f u.n over each boundary of `Flow rate boundaries`. */
  template <int dim>
  class FlowRates : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Flow rates");
      prm.declare_entry("Flow rate boundaries",
                        "",
                        Patterns::Anything(),
                        "Boundary names, comma separated: flow_rate_<name> = integral of "
                        "alpha_f u.n (m^3/s, per unit depth in 2D), alpha_f of the prm and of "
                        "the grains.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Flow rates");
      names = split_and_trim(prm.get("Flow rate boundaries"), ',');
      prm.leave_subsection();
      check_input(!names.empty(),
                  "The `flow rates` postprocessor in `List` of `subsection Postprocess` needs "
                  "`Flow rate boundaries` in `" +
                    where + "`.");
      rates.assign(names.size(), 0.);
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<FluidSolver<dim>>() != nullptr,
                  "The `flow rates` postprocessor in `List` of `subsection Postprocess` needs "
                  "the fluid: set `Enabled = true` in `subsection Fluid`, or remove `flow "
                  "rates` from `List`.");
      for (const auto &name : names)
        context.boundaries.id(name, "Flow rate boundaries` in `" + where);
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid = context.template find<FluidSolver<dim>>();
      boundaries.clear();
      columns.clear();
      for (const auto &name : names)
        {
          boundaries.push_back(context.boundaries.id(name, "Flow rate boundaries` in `" + where));
          columns.push_back("flow_rate_" + context.boundaries.names.at(boundaries.back()));
        }
    }

    void
    execute(const SimulationContext<dim> &) override
    {
      rates = fluid->flow_rates(boundaries);
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      for (unsigned int b = 0; b < columns.size(); ++b)
        statistics.add(columns[b], rates[b]);
    }

    std::string
    save_state() const override
    {
      return save_numbers(rates);
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> saved = load_numbers(state);
      if (saved.size() == rates.size())
        rates = saved;
    }

  private:
    std::vector<std::string>        names, columns;
    std::vector<types::boundary_id> boundaries;
    FluidSolver<dim>               *fluid = nullptr;
    std::vector<double>             rates;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::FlowRates,
                      "flow rates",
                      "The volume flux int alpha_f u.n through boundaries (flow_rate_<name>; "
                      "see `subsection Flow rates`).")
