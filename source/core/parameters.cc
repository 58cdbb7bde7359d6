// Declarations and parsing of core's parameter subsections.
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vofdem
{
  using dealii::ParameterHandler;

  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  void
  SimulationControlParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Simulation control");
    prm.declare_entry("Method",
                      "transient",
                      Selection("transient|steady"),
                      "`transient`: march in time to `End time`. `steady`: the "
                      "fluid solves for the steady state `Steady cycles` times, "
                      "with the mesh adapted in between (subsection Adaptivity); "
                      "one statistics row per cycle, `time` counting the cycles.");
    prm.declare_entry("Steady cycles",
                      "1",
                      Integer(1),
                      "Number of steady solves when `Method = steady`.");
    prm.declare_entry("Time step",
                      "1e-3",
                      Double(0.),
                      "Largest time step (s). Physics may take smaller ones "
                      "(CFL, contact time); the last step ends on `End time`.");
    prm.declare_entry("End time", "1", Double(0.), "Simulated time to reach (s).");
    prm.declare_entry("Maximum number of steps",
                      "0",
                      Integer(0),
                      "Stop after this many time steps even before `End time` "
                      "(0: no limit).");
    prm.declare_entry("Random seed",
                      "12345",
                      Integer(0),
                      "Seed of every random number used (insertion jitter, "
                      "turbulent fluctuations); results do not depend on the "
                      "number of MPI ranks.");
    prm.declare_entry("Progress every",
                      "0",
                      Integer(0),
                      "Print a progress line every this many steps; 0 prints one "
                      "updating line on a terminal and about 10 lines otherwise.");
    prm.leave_subsection();
  }



  void
  SimulationControlParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Simulation control");
    method         = prm.get("Method") == "steady" ? Method::steady : Method::transient;
    time_step      = get_positive(prm, "Time step", "subsection Simulation control");
    end_time       = prm.get_double("End time");
    maximum_steps  = prm.get_integer("Maximum number of steps");
    steady_cycles  = prm.get_integer("Steady cycles");
    random_seed    = prm.get_integer("Random seed");
    progress_every = prm.get_integer("Progress every");
    prm.leave_subsection();
  }



  void
  OutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Directory",
                      "output",
                      dealii::Patterns::FileName(dealii::Patterns::FileName::output),
                      "Folder for everything the run writes (statistics.csv, "
                      "fields, particles, checkpoints), relative to the working "
                      "directory. It is created if missing.");
    prm.declare_entry(
      "Overwrite",
      "false",
      Bool(),
      "If the folder already holds a run (statistics.csv with rows, or checkpoints), "
      "`false` stops before any work; `true` replaces that run's "
      "files.");
    prm.declare_entry("Format",
                      "vtu",
                      Selection("vtu|hdf5|none"),
                      "Field output: `vtu` writes PVD/PVTU, `hdf5` writes "
                      "HDF5 with an XDMF index, `none` writes no fields. "
                      "Particles are always PVTU.");
    prm.declare_entry("Frequency",
                      "1",
                      Integer(0),
                      "Write fields and particles every this many steps, and at "
                      "the start and the end (0: only at the start and the end).");
    prm.declare_entry("Statistics interval",
                      "1",
                      Integer(1),
                      "Write a row of statistics.csv every this many steps, and at the first and "
                      "the last step of a run (1: every step). A long DEM run need not pay "
                      "for rows nobody reads; a diverging run is then found at the next row.");
    prm.declare_entry("Write fields", "true", Bool(), "Write the mesh fields.");
    prm.declare_entry("Write particles", "true", Bool(), "Write the particles.");
    prm.leave_subsection();
  }



  void
  OutputParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    directory           = prm.get("Directory");
    overwrite           = prm.get_bool("Overwrite");
    format              = prm.get("Format");
    frequency           = prm.get_integer("Frequency");
    statistics_interval = prm.get_integer("Statistics interval");
    write_fields        = prm.get_bool("Write fields") && format != "none";
    write_particles     = prm.get_bool("Write particles");
    prm.leave_subsection();
    check_input(!directory.empty(),
                "`set Directory` in `subsection Output` is empty; give a folder "
                "name such as `output`.");
  }



  void
  CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    prm.declare_entry("Frequency",
                      "0",
                      Integer(0),
                      "Write a checkpoint every this many steps (0: never by step "
                      "count).");
    prm.declare_entry("Wall time interval",
                      "0",
                      Double(0.),
                      "Write a checkpoint when this many minutes of wall time "
                      "have passed since the last one (0: never by wall time).");
    prm.declare_entry("At end", "true", Bool(), "Write a checkpoint when the run ends.");
    prm.declare_entry("Resume",
                      "false",
                      Bool(),
                      "Continue from the newest complete checkpoint in the "
                      "output folder instead of starting anew, with the same "
                      "scene. On the same number of MPI ranks the run continues "
                      "bit for bit; on another number the mesh is repartitioned.");
    prm.leave_subsection();
  }



  void
  CheckpointParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    frequency    = prm.get_integer("Frequency");
    wall_minutes = prm.get_double("Wall time interval");
    at_end       = prm.get_bool("At end");
    resume       = prm.get_bool("Resume");
    prm.leave_subsection();
  }



  std::string
  trim(const std::string &text)
  {
    const auto first = text.find_first_not_of(" \t\n\r");
    if (first == std::string::npos)
      return "";
    const auto last = text.find_last_not_of(" \t\n\r");
    return text.substr(first, last - first + 1);
  }



  std::vector<std::string>
  split_and_trim(const std::string &text, const char separator)
  {
    std::vector<std::string> result;
    std::stringstream        ss(text);
    std::string              item;
    while (std::getline(ss, item, separator))
      {
        item = trim(item);
        if (!item.empty())
          result.push_back(item);
      }
    return result;
  }



  bool
  subsection_enabled(ParameterHandler &prm, const std::string &subsection)
  {
    prm.enter_subsection(subsection);
    const bool result = prm.get_bool("Enabled");
    prm.leave_subsection();
    return result;
  }



  double
  get_positive(ParameterHandler &prm, const std::string &entry, const std::string &where)
  {
    const double value = prm.get_double(entry);
    check_input(value > 0,
                "`" + entry + "` in `" + where + "` must be greater than zero (it is " +
                  prm.get(entry) + ").");
    return value;
  }



  std::vector<double>
  get_double_list(ParameterHandler &prm, const std::string &entry)
  {
    return parse_double_list(prm.get(entry), entry);
  }



  std::vector<std::pair<dealii::Point<3>, dealii::Tensor<1, 3>>>
  get_planes(ParameterHandler &prm, const std::string &entry, const std::string &where)
  {
    std::vector<std::pair<dealii::Point<3>, dealii::Tensor<1, 3>>> planes;
    for (const auto &text : split_and_trim(prm.get(entry), ';'))
      {
        const std::string form = "`" + entry + "` in `" + where + "`: '" + text +
                                 "' is not 'x, y, z : nx, ny, nz' (a point and a normal).";
        const auto parts = split_and_trim(text, ':');
        check_input(parts.size() == 2, form);
        const auto point  = parse_double_list(parts[0], entry),
                   normal = parse_double_list(parts[1], entry);
        check_input(point.size() == 3 && normal.size() == 3, form);
        dealii::Point<3>     x;
        dealii::Tensor<1, 3> n;
        for (unsigned int d = 0; d < 3; ++d)
          {
            x[d] = point[d];
            n[d] = normal[d];
          }
        check_input(n.norm() > 0,
                    "`" + entry + "` in `" + where + "`: the normal of '" + text + "' is zero.");
        planes.emplace_back(x, n / n.norm());
      }
    return planes;
  }



  bool
  parse_number(const std::string &text, double &value)
  {
    const std::string trimmed = trim(text);
    if (trimmed.empty())
      return false;
    char        *end    = nullptr;
    const double number = std::strtod(trimmed.c_str(), &end);
    if (end != trimmed.c_str() + trimmed.size() || !std::isfinite(number))
      return false;
    value = number;
    return true;
  }



  std::vector<double>
  parse_double_list(const std::string &text, const std::string &entry)
  {
    std::vector<double> result;
    for (const auto &item : split_and_trim(text, ','))
      {
        double value = 0;
        check_input(parse_number(item, value), "`" + entry + "`: '" + item + "' is not a number");
        result.push_back(value);
      }
    return result;
  }



  template <int dim>
  dealii::Point<dim>
  get_point(ParameterHandler &prm, const std::string &entry, const std::string &where)
  {
    const auto values = get_double_list(prm, entry);
    check_input(values.size() == dim,
                "`" + entry + "` in `" + where + "` has " + std::to_string(values.size()) +
                  " numbers, but the scene is " + std::to_string(dim) + "D: give " +
                  std::to_string(dim) + " comma-separated coordinates.");
    dealii::Point<dim> p;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] = values[d];
    return p;
  }

  template dealii::Point<2>
  get_point<2>(ParameterHandler &, const std::string &, const std::string &);
  template dealii::Point<3>
  get_point<3>(ParameterHandler &, const std::string &, const std::string &);
} // namespace vofdem
