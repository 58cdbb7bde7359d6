// `subsection Postprocess`: the listed postprocessors, run at an interval and at the end.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <vofdem/postprocess/postprocessor.h>

#include <memory>
#include <string>
#include <vector>

namespace vofdem
{
  /**
   * Owned by Simulation<dim>: builds the postprocessors of `List`, asks them to check the
   * scene, and executes them at the state after a step when one is due: at the first state
   * of a run, then whenever the simulated time reaches the next multiple of `Interval`
   * (every step for 0); and once more at the end of the run if its last step was not due.
   * Their statistics columns follow those of the physics, in the order of `List`, and
   * repeat the values of the last output of the schedule.
   */
  template <int dim>
  class Postprocessing
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** Each postprocessor's check(). */
    void
    check(const SimulationContext<dim> &context) const;

    bool
    empty() const
    {
      return postprocessors.empty();
    }

    /** Open the files (on resume, after load_state(): keep the rows up to the last output of
        the schedule before the checkpoint). */
    void
    open_files(const SimulationContext<dim> &context, const bool resume);

    /** Execute the postprocessors if an output of the schedule is due at the present
        state (before the statistics row of the step). */
    void
    execute_if_due(const SimulationContext<dim> &context);

    /**
     * At the end of a run, after its last statistics row and checkpoint: execute if the
     * last step had no output. This output is outside the schedule: no statistics row shows
     * it, no checkpoint holds it, and a run resumed from the last checkpoint drops its rows
     * (the unbroken run never wrote them), so that a run in parts writes what one run does.
     */
    void
    execute_at_end(const SimulationContext<dim> &context);

    void
    add_statistics(Statistics &statistics) const;

    std::string
    save_state() const;

    void
    load_state(const std::string &state);

    std::vector<std::string>
    output_files() const;

  private:
    std::vector<std::unique_ptr<Postprocessor<dim>>> postprocessors;
    /** `Interval` (s of simulated time; 0: every step). */
    double interval = 0;
    /** The time of the next output of the schedule. */
    double next_time = 0;
    /** The time of the last output of the schedule (-1: none yet). */
    double last_scheduled_time = -1;
    /** The step of the last output of the schedule (-1: none yet). */
    long long last_scheduled_step = -1;
  };
} // namespace vofdem
