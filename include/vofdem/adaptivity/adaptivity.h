// Adaptive refinement: when and how far to refine, driven by the registered indicators.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <vofdem/adaptivity/refinement_indicator.h>

#include <memory>
#include <vector>

namespace vofdem
{
  /** `subsection Adaptivity`: flags cells of the triangulation for refinement. */
  template <int dim>
  class Adaptivity
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    void
    parse_parameters(dealii::ParameterHandler &prm, const unsigned int initial_level);

    bool
    enabled() const
    {
      return frequency > 0;
    }

    /** Adapt after this step? */
    bool
    due(const unsigned int step) const
    {
      return enabled() && step > 0 && step % frequency == 0;
    }

    unsigned int
    initial_cycles() const
    {
      return enabled() ? n_initial_cycles : 0;
    }

    /** Let each indicator check the scene, before any work. */
    void
    check(const SimulationContext<dim> &context) const
    {
      for (const auto &indicator : indicators)
        indicator->check(context);
    }

    /**
     * Compute the indicators and set refine/coarsen flags within the level
     * limits. Returns false if no cell is flagged (then nothing needs to change).
     */
    bool
    flag_cells(const SimulationContext<dim> &context) const;

    unsigned int
    maximum_level() const
    {
      return max_level;
    }

  private:
    unsigned int                                           frequency        = 0;
    unsigned int                                           n_initial_cycles = 0;
    unsigned int                                           min_level        = 0;
    unsigned int                                           max_level        = 0;
    std::string                                            strategy;
    double                                                 refine_fraction   = 0.3;
    double                                                 coarsen_fraction  = 0.1;
    double                                                 refine_threshold  = 0.5;
    double                                                 coarsen_threshold = 0.1;
    std::vector<std::unique_ptr<RefinementIndicator<dim>>> indicators;
  };
} // namespace vofdem
