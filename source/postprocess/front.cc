// The `front` postprocessor: how far the free surface has run along a boundary (a surge front).
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>
#include <vofdem/vof/phase_fraction.h>

#include <limits>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Front";
  }

  /** front_position: the alpha_1 = 0.5 crossing farthest in +x along `Front boundary`
      (PhaseFraction::front_position()) from `Front origin`; 0 while there is none. */
  template <int dim>
  class Front : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Front");
      prm.declare_entry("Front boundary",
                        "",
                        Patterns::Anything(),
                        "Boundary along which `front_position` is measured (the alpha_1 = 0.5 "
                        "crossing farthest in +x, interpolated between cell centres).");
      prm.declare_entry("Front origin",
                        "0",
                        Patterns::Double(),
                        "x of the wall the front is measured from (m).");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Front");
      boundary_name = trim(prm.get("Front boundary"));
      origin        = prm.get_double("Front origin");
      prm.leave_subsection();
      check_input(!boundary_name.empty(),
                  "The `front` postprocessor in `List` of `subsection Postprocess` needs "
                  "`Front boundary` in `" +
                    where + "`.");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<PhaseFraction<dim>>() != nullptr,
                  "The `front` postprocessor in `List` of `subsection Postprocess` needs the "
                  "free surface: set `Enabled = true` in `subsection VOF`, or remove `front` "
                  "from `List`.");
      context.boundaries.id(boundary_name, "Front boundary` in `" + where);
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      phase_fraction = context.template find<PhaseFraction<dim>>();
      phase_fraction->measure_front(
        context.boundaries.id(boundary_name, "Front boundary` in `" + where));
    }

    void
    execute(const SimulationContext<dim> &) override
    {
      const double front = phase_fraction->front_position();
      position           = front == -std::numeric_limits<double>::max() ? 0. : front - origin;
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("front_position", position);
    }

    std::string
    save_state() const override
    {
      return save_numbers({position});
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> v = load_numbers(state);
      if (v.size() == 1)
        position = v[0];
    }

  private:
    std::string         boundary_name;
    double              origin         = 0;
    PhaseFraction<dim> *phase_fraction = nullptr;
    double              position       = 0;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::Front,
                      "front",
                      "The position of the free surface's front along a boundary "
                      "(front_position; see `subsection Front`).")
