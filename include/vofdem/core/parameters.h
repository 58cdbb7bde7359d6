// The scene's parameters owned by core: simulation control, output, checkpoints, and helpers.
#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace vofdem
{
  /** `subsection Simulation control`. */
  struct SimulationControlParameters
  {
    enum class Method
    {
      transient,
      steady
    };
    Method       method         = Method::transient;
    double       time_step      = 1e-3;
    double       end_time       = 1.;
    unsigned int maximum_steps  = 0;
    unsigned int steady_cycles  = 1;
    unsigned int random_seed    = 12345;
    unsigned int progress_every = 0;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /** `subsection Output`. */
  struct OutputParameters
  {
    std::string  directory = "output";
    bool         overwrite = false;
    std::string  format    = "vtu";
    unsigned int frequency = 1;
    /** A statistics.csv row every this many steps (and at the start, the end, checkpoints). */
    unsigned int statistics_interval = 1;
    bool         write_fields        = true;
    bool         write_particles     = true;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /** `subsection Checkpoint`. */
  struct CheckpointParameters
  {
    unsigned int frequency    = 0;
    double       wall_minutes = 0;
    bool         at_end       = true;
    bool         resume       = false;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /**
   * Read a comma-separated list of `dim` numbers from entry `entry` of the
   * current subsection; `where` names the subsection path for the message.
   */
  template <int dim>
  dealii::Point<dim>
  get_point(dealii::ParameterHandler &prm, const std::string &entry, const std::string &where);

  /** The `Enabled` entry of the top-level subsection `subsection` (a physics switch). */
  bool
  subsection_enabled(dealii::ParameterHandler &prm, const std::string &subsection);

  /** prm.get_double(entry), which must be > 0; `where` names the subsection path. */
  double
  get_positive(dealii::ParameterHandler &prm, const std::string &entry, const std::string &where);

  /** Read a comma-separated list of numbers of any length. */
  std::vector<double>
  get_double_list(dealii::ParameterHandler &prm, const std::string &entry);

  /** A comma-separated list of numbers of any length; `entry` names it in the message. */
  std::vector<double>
  parse_double_list(const std::string &text, const std::string &entry);

  /**
   * Planes 'x, y, z : nx, ny, nz', separated by ';', from entry `entry` of the current
   * subsection (`where` names it): a point on each and its unit normal.
   */
  std::vector<std::pair<dealii::Point<3>, dealii::Tensor<1, 3>>>
  get_planes(dealii::ParameterHandler &prm, const std::string &entry, const std::string &where);

  /** Split "a, b; c" at `separator` and trim white space; empty items are dropped. */
  std::vector<std::string>
  split_and_trim(const std::string &text, const char separator);

  /**
   * Is `text` (white space around it ignored) one finite number and nothing else? Then it
   * is stored in `value` (the only place the project converts a prm number by hand: lists,
   * points, and the entries that take a number or an expression or `auto`).
   */
  bool
  parse_number(const std::string &text, double &value);

  /** Leading and trailing white space removed. */
  std::string
  trim(const std::string &text);
} // namespace vofdem
