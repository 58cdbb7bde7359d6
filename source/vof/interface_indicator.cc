// The `interface` refinement indicator: a band of cells around the free surface, from
// PhaseFraction<dim>::interface_band().

#include <deal.II/base/bounding_box.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/grid/grid_tools.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/input_error.h>
#include <vofdem/vof/phase_fraction.h>

#include <cmath>
#include <limits>
#include <string>

namespace vofdem
{
  using namespace dealii;

  /** The `interface` refinement indicator: a band of cells around the free surface. */
  template <int dim>
  class InterfaceIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Interface indicator");
      prm.declare_entry("Band",
                        "2",
                        Patterns::Integer(0, 50),
                        "Cells (face neighbours, repeated) on each side of the cells holding "
                        "the interface that are refined with them.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Interface indicator");
      band = prm.get_integer("Band");
      prm.leave_subsection();
      max_level = prm.get_integer("Maximum level");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<PhaseFraction<dim>>() != nullptr,
                  "`Indicators = interface` in `subsection Adaptivity` refines around the "
                  "free surface, but the scene has no phase fraction: set `Enabled = true` "
                  "in `subsection VOF`, or choose another indicator.");
      // The band, 2 Band + 1 cells of the finest level, must be narrower than the domain
      // along its longest axis (a thin 3D slice is narrower than the band across the
      // slice, where the band spans it anyway; only a band wider than the whole domain
      // refines every cell).
      double coarse = std::numeric_limits<double>::max();
      for (const auto &cell : context.triangulation.cell_iterators_on_level(0))
        coarse =
          std::min(coarse, cell->minimum_vertex_distance()); // the coarse mesh is on every rank
      const auto box   = GridTools::compute_bounding_box(context.triangulation);
      double     width = 0;
      for (unsigned int d = 0; d < dim; ++d)
        width = std::max(width, box.side_length(d));
      const double finest = coarse / std::pow(2., max_level);
      check_input((2 * band + 1) * finest < width,
                  "`Band` in `subsection Adaptivity / subsection Interface indicator` is " +
                    std::to_string(band) + " cells on each side: at `Maximum level` " +
                    std::to_string(max_level) + " (cells of " + std::to_string(finest) +
                    " m) the band is wider than the domain's longest side (" +
                    std::to_string(width) +
                    " m), so every cell would be refined. Reduce `Band` or raise `Maximum "
                    "level`.");
    }

    void
    compute(const SimulationContext<dim> &context, dealii::Vector<float> &indicator) const override
    {
      context.template find<PhaseFraction<dim>>()->interface_band(band, indicator);
    }

  private:
    unsigned int band      = 2;
    unsigned int max_level = 10;
  };



} // namespace vofdem


VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::InterfaceIndicator,
                      "interface",
                      "1 in a band of `Band` cells around the free surface (alpha_1 between "
                      "0 and 1, or a jump across a face), 0 elsewhere: with `Strategy = "
                      "threshold` the band is refined to `Maximum level` and the rest coarsened; "
                      "needs `subsection VOF`.")