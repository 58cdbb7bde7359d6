// Postprocessors: pluggable, chosen by name in `subsection Postprocess`.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <vofdem/core/physics.h>
#include <vofdem/core/registry.h>

#include <string>
#include <vector>

namespace vofdem
{
  class Statistics;

  /**
   * A postprocessor reduces the state of the scene to numbers of its own: files in the
   * output folder and columns of statistics.csv. Postprocessing<dim> runs the ones listed in
   * `List`, each at the times of its `Interval` and at the last step of a run; a
   * postprocessor only computes and writes when asked, and never changes the state of a
   * physics (it may ask one, in connect(), to prepare a measurement with each mesh).
   *
   * Its entries are in `subsection Postprocess / subsection <Name>`: its registered name
   * with a capital first letter (`bed profile`: `subsection Bed profile`), where
   * Postprocessing<dim> also declares its `Interval`.
   *
   * Every hook is collective (called on every rank); a file is written by rank 0 alone.
   */
  template <int dim>
  class Postprocessor
  {
  public:
    virtual ~Postprocessor() = default;

    virtual void
    parse_parameters(dealii::ParameterHandler &)
    {}

    /** Once every physics is built, before they connect (Physics::connect()): ask them for
        what must exist before their setup (e.g. a particle property of its own). */
    virtual void
    prepare(const SimulationContext<dim> &)
    {}
    /** Check that the scene has what the postprocessor needs (InputError if not); called
        once every physics is built, before any work. */
    virtual void
    check(const SimulationContext<dim> &) const
    {}

    /** After check(), before the mesh's dofs exist (setup_dofs() or a resume's
        deserialize()): find the physics it reads and ask them for what they must prepare
        with each mesh (e.g. the dofs of a boundary whose force is measured). */
    virtual void
    connect(const SimulationContext<dim> &)
    {}

    /**
     * Open its files in context.output_directory (collective). `keep_until_time` < 0: a
     * new run, the files start anew. Otherwise a resumed run: keep the rows of the earlier
     * run up to and including that time (the last output of the schedule before the
     * checkpoint) and append after them.
     */
    virtual void
    open_files(const SimulationContext<dim> & /*context*/, const double /*keep_until_time*/)
    {}

    /** Compute at the present state and write its rows for context.time.time. */
    virtual void
    execute(const SimulationContext<dim> &context) = 0;

    /** Its columns of statistics.csv: the same columns in every row (the values of the last
        execute(), which always comes before the first row). */
    virtual void
    add_statistics(Statistics &) const
    {}

    /** State that a resumed run needs (e.g. the values the statistics columns repeat). */
    virtual std::string
    save_state() const
    {
      return {};
    }

    virtual void
    load_state(const std::string &)
    {}

    /** The files it writes, for the closing line and for `Overwrite = true`. */
    virtual std::vector<std::string>
    output_files() const
    {
      return {};
    }
  };

  template <int dim>
  using PostprocessorRegistry = Registry<Postprocessor<dim>>;
} // namespace vofdem
