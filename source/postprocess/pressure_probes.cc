// The `pressure probes` postprocessor: p* at points and the drop of its mean between boundaries.
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include <cstdlib>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Pressure probes";
  }

  /**
   * The reduced pressure p* like the taps of an experiment: pressure_1, pressure_2, ... at
   * `Pressure points` (with two points also pressure_difference = p*(1) - p*(2)), and
   * pressure_drop = mean p* over one boundary minus that over another.
   */
  template <int dim>
  class PressureProbes : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Pressure probes");
      prm.declare_entry("Pressure points",
                        "",
                        Patterns::Anything(),
                        "Points, separated by ';', where p* is written (pressure_1, "
                        "pressure_2, ...); with two points also pressure_difference = "
                        "p*(1) - p*(2).");
      prm.declare_entry("Pressure drop boundaries",
                        "",
                        Patterns::Anything(),
                        "Two boundary names 'a, b': pressure_drop = mean p* over a minus mean "
                        "p* over b (Pa), for example the inlet and the outlet of a bed; empty "
                        "for none.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Pressure probes");
      points.clear();
      for (const auto &item : split_and_trim(prm.get("Pressure points"), ';'))
        {
          const auto numbers = split_and_trim(item, ',');
          check_input(numbers.size() == dim,
                      "`Pressure points` in `" + where + "`: '" + item + "' needs " +
                        std::to_string(dim) + " comma-separated coordinates.");
          Point<dim> p;
          for (unsigned int d = 0; d < dim; ++d)
            {
              check_input(parse_number(numbers[d], p[d]),
                          "`Pressure points` in `" + where + "`: '" + numbers[d] +
                            "' is not a number.");
            }
          points.push_back(p);
        }
      drop_names = split_and_trim(prm.get("Pressure drop boundaries"), ',');
      check_input(drop_names.empty() || drop_names.size() == 2,
                  "`Pressure drop boundaries` in `" + where +
                    "` needs two boundary names 'a, b' (or nothing).");
      prm.leave_subsection();
      check_input(!points.empty() || !drop_names.empty(),
                  "The `pressure probes` postprocessor in `List` of `subsection Postprocess` "
                  "measures nothing: give `Pressure points` or `Pressure drop boundaries` in `" +
                    where + "`.");
      values.assign(points.size() + (drop_names.empty() ? 0 : 1), 0.);
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<FluidSolver<dim>>() != nullptr,
                  "The `pressure probes` postprocessor in `List` of `subsection Postprocess` "
                  "needs the fluid: set `Enabled = true` in `subsection Fluid`, or remove "
                  "`pressure probes` from `List`.");
      for (const auto &name : drop_names)
        context.boundaries.id(name, "Pressure drop boundaries` in `" + where);
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid = context.template find<FluidSolver<dim>>();
      drop_boundaries.clear();
      for (const auto &name : drop_names)
        drop_boundaries.push_back(
          context.boundaries.id(name, "Pressure drop boundaries` in `" + where));
    }

    void
    execute(const SimulationContext<dim> &) override
    {
      const std::vector<double> p =
        fluid->pressure_at(points, "`Pressure points` in `" + where + "`");
      for (unsigned int i = 0; i < p.size(); ++i)
        values[i] = p[i];
      if (!drop_boundaries.empty())
        {
          const std::vector<double> mean = fluid->mean_boundary_pressure(drop_boundaries);
          values.back()                  = mean[0] - mean[1];
        }
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      for (unsigned int i = 0; i < points.size(); ++i)
        statistics.add("pressure_" + std::to_string(i + 1), values[i]);
      if (points.size() == 2)
        statistics.add("pressure_difference", values[0] - values[1]);
      if (!drop_boundaries.empty())
        statistics.add("pressure_drop", values.back());
    }

    std::string
    save_state() const override
    {
      return save_numbers(values);
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> saved = load_numbers(state);
      if (saved.size() == values.size())
        values = saved;
    }

  private:
    std::vector<Point<dim>>         points;
    std::vector<std::string>        drop_names;
    std::vector<types::boundary_id> drop_boundaries;
    FluidSolver<dim>               *fluid = nullptr;
    /** p* at each point, then the pressure drop (if any). */
    std::vector<double> values;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::PressureProbes,
                      "pressure probes",
                      "p* at points (pressure_1, pressure_2, ..., pressure_difference) and the "
                      "drop of its mean between two boundaries (pressure_drop; see "
                      "`subsection Pressure probes`).")
