// Refinement indicators: pluggable, chosen by name in `subsection Adaptivity`.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <vofdem/core/physics.h>
#include <vofdem/core/registry.h>

namespace dealii
{
  template <typename Number>
  class Vector;
}

namespace vofdem
{
  /**
   * An indicator gives one non-negative number per active cell (only the
   * locally owned entries are read); larger means "refine here". Indicators
   * listed together in `Indicators` are each divided by their global maximum
   * and summed.
   */
  template <int dim>
  class RefinementIndicator
  {
  public:
    virtual ~RefinementIndicator() = default;

    virtual void
    parse_parameters(dealii::ParameterHandler &)
    {}

    /** Check that the scene has what the indicator needs (InputError if not). */
    virtual void
    check(const SimulationContext<dim> &) const
    {}

    virtual void
    compute(const SimulationContext<dim> &context, dealii::Vector<float> &indicator) const = 0;
  };

  template <int dim>
  using RefinementIndicatorRegistry = Registry<RefinementIndicator<dim>>;
} // namespace vofdem
