// statistics.csv: one row per time step (or steady cycle), columns added by each module.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace vofdem
{
  /**
   * Collects one row of named scalars per step and appends it to
   * statistics.csv on rank 0. The first row fixes the columns and their order;
   * every later row must give exactly the same columns (a physics that
   * forgets one is a bug, caught here). Doubles are written with 15
   * significant digits, integers exactly. Every value added must be the same
   * on all ranks (reduce before adding).
   */
  class Statistics
  {
  public:
    Statistics(const MPI_Comm comm);

    /**
     * Open the file. With `keep_until_step` set (on resume), the rows of an
     * earlier run up to and including that step are kept and the header must
     * match the columns of the new rows; otherwise the file is started anew.
     */
    void
    open(const std::string &filename, const long long keep_until_step = -1);

    void
    add(const std::string &column, const double value);

    void
    add_integer(const std::string &column, const long long value);

    /** Write the row collected since the last call and start a new one. */
    void
    end_row();

    /** The name of the first column of the current row that is NaN or infinite, or "". */
    std::string
    first_non_finite() const;

    /** The value of a column in the current (unfinished) row; for tests and checks. */
    double
    current(const std::string &column) const;

  private:
    void
    add_formatted(const std::string &column, const std::string &text, double value);

    MPI_Comm                 comm;
    std::string              filename;
    std::vector<std::string> columns;
    std::vector<std::string> row_columns;
    std::vector<std::string> row_texts;
    std::vector<double>      row_values;
    std::vector<std::string> header_from_file;
    bool                     header_written = false;
    std::ofstream            file;
  };
} // namespace vofdem
