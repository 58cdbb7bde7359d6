// The `surface elevation` postprocessor: the height of the free surface on vertical lines.
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>
#include <vofdem/vof/phase_fraction.h>

#include <cmath>
#include <cstdlib>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Surface elevation";
  }

  /** surface_elevation_1, _2, ...: PhaseFraction::surface_elevations() on the lines of
      `Surface elevation points`, like wave gauges. */
  template <int dim>
  class SurfaceElevation : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Surface elevation");
      prm.declare_entry("Surface elevation points",
                        "",
                        Patterns::Anything(),
                        "Vertical lines along which the free-surface elevation is written "
                        "(columns surface_elevation_1, _2, ...: the highest alpha_1 = 0.5 "
                        "crossing, water below, interpolated between the centres of the cells "
                        "the line passes): x in 2D, `x, y` in 3D, separated by `;`.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Surface elevation");
      lines.clear();
      for (const auto &item : split_and_trim(prm.get("Surface elevation points"), ';'))
        {
          const auto            numbers = split_and_trim(item, ',');
          std::array<double, 2> point{{0., 0.}};
          bool                  good = numbers.size() == dim - 1;
          for (unsigned int c = 0; good && c < dim - 1; ++c)
            {
              good = parse_number(numbers[c], point[c]);
            }
          check_input(good,
                      "`Surface elevation points` in `" + where + "`: '" + item + "' is not " +
                        (dim == 2 ? "an x coordinate" : "a pair `x, y`") +
                        " (the lines are vertical; separate them with `;`).");
          lines.push_back(point);
        }
      prm.leave_subsection();
      check_input(!lines.empty(),
                  "The `surface elevation` postprocessor in `List` of `subsection Postprocess` "
                  "needs `Surface elevation points` in `" +
                    where + "`.");
      elevations.assign(lines.size(), 0.);
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<PhaseFraction<dim>>() != nullptr,
                  "The `surface elevation` postprocessor in `List` of `subsection Postprocess` "
                  "needs the free surface: set `Enabled = true` in `subsection VOF`, or remove "
                  "`surface elevation` from `List`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      phase_fraction = context.template find<PhaseFraction<dim>>();
      phase_fraction->measure_surface_elevation(lines,
                                                "`Surface elevation points` in `" + where + "`");
    }

    void
    execute(const SimulationContext<dim> &) override
    {
      elevations = phase_fraction->surface_elevations();
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      for (unsigned int e = 0; e < elevations.size(); ++e)
        statistics.add("surface_elevation_" + std::to_string(e + 1), elevations[e]);
    }

    std::string
    save_state() const override
    {
      return save_numbers(elevations);
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> v = load_numbers(state);
      if (v.size() == elevations.size())
        elevations = v;
    }

  private:
    std::vector<std::array<double, 2>> lines;
    PhaseFraction<dim>                *phase_fraction = nullptr;
    std::vector<double>                elevations;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::SurfaceElevation,
                      "surface elevation",
                      "The free-surface elevation on vertical lines, like wave gauges "
                      "(surface_elevation_1, _2, ...; see `subsection Surface elevation`).")
