// `Indicators = void fraction`: the range of alpha_f over each cell, the refinement
// indicator of VoidFraction<dim>.

#include <deal.II/lac/vector.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/physics_registry.h>

#include "void_fraction_data.h"

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  template <int dim>
  void
  VoidFraction<dim>::indicator(Vector<float> &values) const
  {
    const auto         &d = *data;
    std::vector<double> alpha(d.fe.n_dofs_per_cell());
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_values(d.fluid_fraction, alpha.begin(), alpha.end());
          values[cell->active_cell_index()] = *std::max_element(alpha.begin(), alpha.end()) -
                                              *std::min_element(alpha.begin(), alpha.end());
        }
  }



  /** `Indicators = void fraction`: refines the bed surface, see VoidFraction::indicator(). */
  template <int dim>
  class VoidFractionIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &)
    {}

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<VoidFraction<dim>>() != nullptr,
                  "The `void fraction` indicator in `subsection Adaptivity` needs "
                  "`Enabled = true` in `subsection Coupling`.");
    }

    void
    compute(const SimulationContext<dim> &context, Vector<float> &values) const override
    {
      context.template find<VoidFraction<dim>>()->indicator(values);
    }
  };



  template void
  VoidFraction<2>::indicator(Vector<float> &) const;
  template void
  VoidFraction<3>::indicator(Vector<float> &) const;
} // namespace vofdem


VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::VoidFractionIndicator,
                      "void fraction",
                      "The range of the coupling's void fraction over the cell: refines the "
                      "surface of a bed and the edge of a fluidised one, coarsens inside a "
                      "packed bed and in clear fluid.")
