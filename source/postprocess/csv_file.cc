// The CSV files of postprocessors.
#include <deal.II/base/mpi.h>

#include <vofdem/core/input_error.h>
#include <vofdem/postprocess/csv_file.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace vofdem
{
  std::string
  csv_number(const double value)
  {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.15g", value);
    return buffer;
  }



  std::string
  save_numbers(const std::vector<double> &values)
  {
    std::ostringstream out;
    out << std::hexfloat;
    for (const double v : values)
      out << v << ' ';
    return out.str();
  }



  std::vector<double>
  load_numbers(const std::string &state)
  {
    std::istringstream  in(state);
    std::vector<double> values;
    std::string         word;
    while (in >> word)
      values.push_back(std::strtod(word.c_str(), nullptr)); // (hexfloat)
    return values;
  }



  void
  CsvFile::open(const MPI_Comm     comm,
                const std::string &filename,
                const std::string &header,
                const double       keep_until_time)
  {
    // Rank 0 does the file work; what it finds is broadcast so that every rank throws
    // together.
    std::string problem;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::vector<std::string> kept;
        if (keep_until_time >= 0)
          {
            std::ifstream in(filename);
            if (!in)
              problem = "Resume: the earlier run's " + filename +
                        " is missing; it is needed to continue it.";
            std::string line;
            if (in && std::getline(in, line) && line != header)
              problem = "Resume: the columns of " + filename + " (" + line +
                        ") differ from those this scene writes (" + header +
                        "); the scene file was changed since the checkpoint. Resume with the "
                        "same scene.";
            // The times as written, so that the row of `keep_until_time` itself compares
            // equal whatever its last digit.
            const double limit = std::strtod(csv_number(keep_until_time).c_str(), nullptr);
            while (problem.empty() && in && std::getline(in, line))
              if (!line.empty() && std::strtod(line.c_str(), nullptr) <= limit)
                kept.push_back(line);
          }
        if (problem.empty())
          {
            file.open(filename, std::ios::out | std::ios::trunc);
            if (!file)
              problem = "Cannot write " + filename +
                        ": check that `set Directory` in `subsection Output` names a writable "
                        "folder.";
          }
        if (problem.empty())
          {
            file << header << '\n';
            for (const auto &line : kept)
              file << line << '\n';
            file.flush();
          }
      }
    problem = dealii::Utilities::MPI::broadcast(comm, problem, 0);
    check_input(problem.empty(), problem);
  }



  void
  CsvFile::add_row(const double time, const std::string &rest)
  {
    file << csv_number(time) << rest << '\n';
  }



  void
  CsvFile::flush()
  {
    if (file.is_open())
      file.flush();
  }
} // namespace vofdem
