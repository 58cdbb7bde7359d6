// statistics.csv writer.
#include <deal.II/base/mpi.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/statistics.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace vofdem
{
  namespace
  {
    std::vector<std::string>
    split_csv_line(const std::string &line)
    {
      std::vector<std::string> result;
      std::stringstream        ss(line);
      std::string              item;
      while (std::getline(ss, item, ','))
        result.push_back(item);
      return result;
    }

    int
    rank_of(const MPI_Comm comm)
    {
      int rank = 0;
      MPI_Comm_rank(comm, &rank);
      return rank;
    }
  } // namespace



  Statistics::Statistics(const MPI_Comm comm)
      : comm(comm)
      , root(rank_of(comm) == 0)
      , last_flush(std::chrono::steady_clock::now())
  {}



  void
  Statistics::open(const std::string &name, const long long keep_until_step)
  {
    filename = name;
    // Rank 0 does the file work; what it finds is broadcast so that every
    // rank throws together (an error on one rank alone would hang the others).
    std::string problem;
    if (rank_of(comm) == 0)
      {
        std::vector<std::string> kept_lines;
        if (keep_until_step >= 0)
          {
            std::ifstream in(filename);
            if (!in)
              problem = "Resume: the earlier run's " + filename +
                        " is missing; it is needed to continue the statistics.";
            std::string line;
            if (in && std::getline(in, line))
              header_from_file = split_csv_line(line);
            while (in && std::getline(in, line))
              {
                if (line.empty())
                  continue;
                long long step = -1;
                try
                  {
                    step = std::stoll(line.substr(0, line.find(',')));
                  }
                catch (...)
                  {
                    problem = "Resume: " + filename +
                              " has a line that does not start with a step number: '" +
                              line.substr(0, 60) + "'.";
                    break;
                  }
                if (step <= keep_until_step)
                  kept_lines.push_back(line);
              }
          }
        if (problem.empty())
          {
            file.open(filename, std::ios::out | std::ios::trunc);
            if (!file)
              problem = "Cannot write " + filename +
                        ": check that `set Directory` in `subsection Output` names a writable "
                        "folder.";
          }
        if (problem.empty() && !header_from_file.empty())
          {
            for (unsigned int i = 0; i < header_from_file.size(); ++i)
              file << (i == 0 ? "" : ",") << header_from_file[i];
            file << '\n';
            for (const auto &line : kept_lines)
              file << line << '\n';
            file.flush();
            header_written = true;
          }
      }
    problem          = dealii::Utilities::MPI::broadcast(comm, problem, 0);
    header_from_file = dealii::Utilities::MPI::broadcast(comm, header_from_file, 0);
    check_input(problem.empty(), problem);
  }



  void
  Statistics::add_value(const std::string_view column, const double value)
  {
    if (header_fixed)
      {
        if (n_in_row >= columns.size() || columns[n_in_row] != column)
          throw RunError("statistics: a row has other columns than the header (a bug): '" +
                         std::string(column) + "' where the header has '" +
                         (n_in_row < columns.size() ? columns[n_in_row] : "") + "'");
        row_values[n_in_row] = value;
      }
    else
      {
        if (std::find(row_columns.begin(), row_columns.end(), column) != row_columns.end())
          throw RunError("statistics column '" + std::string(column) +
                         "' was added twice in one row (a bug)");
        row_columns.emplace_back(column);
        row_values.push_back(value);
      }
    ++n_in_row;
  }



  void
  Statistics::add(const std::string_view column, const double value)
  {
    if (root)
      {
        char buffer[64];
        std::snprintf(buffer, sizeof(buffer), n_in_row == 0 ? "%.15g" : ",%.15g", value);
        line += buffer;
      }
    add_value(column, value);
  }



  void
  Statistics::add_integer(const std::string_view column, const long long value)
  {
    if (root)
      {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), n_in_row == 0 ? "%lld" : ",%lld", value);
        line += buffer;
      }
    add_value(column, static_cast<double>(value));
  }



  double
  Statistics::current(const std::string &column) const
  {
    const auto &in_row = names();
    const auto  it     = std::find(in_row.begin(), in_row.begin() + n_in_row, column);
    if (it == in_row.begin() + n_in_row)
      throw RunError("statistics column '" + column + "' is not in this row");
    return row_values[it - in_row.begin()];
  }



  std::string
  Statistics::first_non_finite() const
  {
    for (unsigned int i = 0; i < n_in_row; ++i)
      if (!std::isfinite(row_values[i]))
        return names()[i];
    return "";
  }



  void
  Statistics::end_row()
  {
    if (!header_fixed)
      {
        columns      = row_columns;
        header_fixed = true;
        row_columns.clear();
        if (!header_from_file.empty() && header_from_file != columns)
          throw InputError("Resume: the columns of " + filename +
                           " differ from those this scene writes; the scene file was changed "
                           "since the checkpoint. Resume with the same scene.");
      }
    else if (n_in_row != columns.size())
      throw RunError("statistics: a row has other columns than the header (a bug)");

    if (root)
      {
        if (!header_written)
          {
            for (unsigned int i = 0; i < columns.size(); ++i)
              file << (i == 0 ? "" : ",") << columns[i];
            file << '\n';
            header_written = true;
          }
        line += '\n';
        file.write(line.data(), line.size());
        line.clear();
        const auto now = std::chrono::steady_clock::now();
        if (now - last_flush > std::chrono::seconds(1))
          {
            file.flush();
            last_flush = now;
          }
      }
    n_in_row = 0;
  }



  void
  Statistics::flush()
  {
    if (root && file.is_open())
      {
        file.flush();
        last_flush = std::chrono::steady_clock::now();
      }
  }
} // namespace vofdem
