// The `bubble` postprocessor: area, centre, rise velocity and circularity of the air region.
#include <vofdem/core/input_error.h>
#include <vofdem/core/statistics.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>
#include <vofdem/vof/phase_fraction.h>

namespace vofdem
{
  using namespace dealii;

  /**
   * bubble_area, bubble_center_y, rise_velocity, circularity of the air region
   * (PhaseFraction::bubble_metrics()), the quantities of the rising-bubble benchmark of
   * Hysing et al.
   */
  template <int dim>
  class Bubble : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &)
    {}

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<PhaseFraction<dim>>() != nullptr,
                  "The `bubble` postprocessor in `List` of `subsection Postprocess` needs the "
                  "free surface: set `Enabled = true` in `subsection VOF`, or remove `bubble` "
                  "from `List`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      phase_fraction = context.template find<PhaseFraction<dim>>();
      phase_fraction->measure_bubble();
    }

    void
    execute(const SimulationContext<dim> &) override
    {
      bubble = phase_fraction->bubble_metrics();
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("bubble_area", bubble.area);
      statistics.add("bubble_center_y", bubble.center_y);
      statistics.add("rise_velocity", bubble.rise_velocity);
      statistics.add("circularity", bubble.circularity);
    }

    std::string
    save_state() const override
    {
      return save_numbers({bubble.area, bubble.center_y, bubble.rise_velocity, bubble.circularity});
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> v = load_numbers(state);
      if (v.size() == 4)
        {
          bubble.area          = v[0];
          bubble.center_y      = v[1];
          bubble.rise_velocity = v[2];
          bubble.circularity   = v[3];
        }
    }

  private:
    PhaseFraction<dim>                        *phase_fraction = nullptr;
    typename PhaseFraction<dim>::BubbleMetrics bubble;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::Bubble,
                      "bubble",
                      "Columns of the air region (alpha_1 < 1): bubble_area, its centre "
                      "bubble_center_y (the last coordinate), rise_velocity (the mean of u "
                      "there), circularity (perimeter of the circle of equal area over the "
                      "perimeter: in 2D the length of the 0.5 contour of the Q1 projection "
                      "alpha~, in 3D int |grad alpha~|).")
