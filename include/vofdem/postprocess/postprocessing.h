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
   * scene, and executes each at the state after a step when it is due on its own schedule:
   * at the first state of a run, then whenever the simulated time reaches the next multiple
   * of its `Interval` (`subsection <Name>`; by default the `Interval` of `subsection
   * Postprocess`; every step for 0); and once more at the end of the run if its last step
   * was not due. Their statistics columns follow those of the physics, in the order of
   * `List`, and repeat the values of each one's last output of its schedule.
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
    /** Postprocessor::prepare() of each, before the physics connect. */
    void
    prepare(const SimulationContext<dim> &context);

    void
    check(const SimulationContext<dim> &context) const;

    /** Each postprocessor's connect(): after check(), before any dofs exist. */
    void
    connect(const SimulationContext<dim> &context);

    bool
    empty() const
    {
      return postprocessors.empty();
    }

    /** Open the files (on resume, after load_state(): keep each one's rows up to the last
        output of its schedule before the checkpoint). */
    void
    open_files(const SimulationContext<dim> &context, const bool resume);

    /** Execute the postprocessors whose output is due at the present state (before the
        statistics row of the step). Without `row` (a step that writes no statistics row,
        `Statistics interval` in `subsection Output`), only those with an `Interval` > 0:
        an interval of 0 means with every row. */
    void
    execute_if_due(const SimulationContext<dim> &context, const bool row = true);

    /**
     * At the end of a run, after its last statistics row and checkpoint: execute those
     * whose schedule had no output at the last step. This output is outside the schedule: no
     * statistics row shows it, no checkpoint holds it, and a run resumed from the last checkpoint
     * drops its rows (the unbroken run never wrote them), so that a run in parts writes what one
     * run does.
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
    /** A postprocessor of `List` and its schedule. */
    struct Scheduled
    {
      std::unique_ptr<Postprocessor<dim>> postprocessor;
      /** Its `Interval` (s of simulated time; 0: every step). */
      double interval = 0;
      /** The time of the next output of its schedule. */
      double next_time = 0;
      /** The time of the last output of its schedule (-1: none yet). */
      double last_time = -1;
      /** The step of the last output of its schedule (-1: none yet). */
      long long last_step = -1;

      bool
      due(const double time) const;
    };

    std::vector<Scheduled> postprocessors;
  };
} // namespace vofdem
