// The `function` refinement indicator: |f(x, t)| at the cell centre.
#include <deal.II/distributed/tria.h>

#include <deal.II/lac/vector.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/function.h>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  class FunctionIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Function indicator");
      declare_function(prm, "0", "Indicator value |f(x,t)| at each cell centre.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Function indicator");
      function =
        parse_function<dim>(prm, 1, "subsection Adaptivity / subsection Function indicator");
      prm.leave_subsection();
    }

    void
    compute(const SimulationContext<dim> &context, Vector<float> &indicator) const override
    {
      function->set_time(context.time.time);
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          indicator[cell->active_cell_index()] = std::abs(function->value(cell->center()));
    }

  private:
    std::unique_ptr<FunctionParser<dim>> function;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::FunctionIndicator,
                      "function",
                      "|f(x,t)| of `Function expression` in `subsection Function indicator` at "
                      "the cell centre; for tests and prescribed refinement regions.")
