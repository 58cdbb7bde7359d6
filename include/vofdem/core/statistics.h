// statistics.csv: one row per time step (or steady cycle), columns added by each module.
#pragma once

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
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
   *
   * A row costs little (it is written every step): after the first row a
   * column is checked against the header by its position, only rank 0 formats
   * the values, and the file is flushed at most once a second and on `flush()`
   * (before a checkpoint, so that a resume finds every row up to it) and when
   * the object is destroyed.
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
    add(const std::string_view column, const double value);

    void
    add_integer(const std::string_view column, const long long value);

    /** Write the row collected since the last call and start a new one. */
    void
    end_row();

    /** Write what rank 0 holds back to the file. */
    void
    flush();

    /** The name of the first column of the current row that is NaN or infinite, or "". */
    std::string
    first_non_finite() const;

    /** The value of a column in the current (unfinished) row; for tests and checks. */
    double
    current(const std::string &column) const;

  private:
    /** Check the column, keep the value; the text (rank 0) is already in `line`. */
    void
    add_value(const std::string_view column, const double value);

    /** The column names of the current row. */
    const std::vector<std::string> &
    names() const
    {
      return header_fixed ? columns : row_columns;
    }

    MPI_Comm    comm;
    bool        root;
    std::string filename;
    /** The header, fixed by the first row. */
    std::vector<std::string> columns;
    bool                     header_fixed = false;
    /** The first row's names as they come. */
    std::vector<std::string> row_columns;
    std::vector<double>      row_values;
    unsigned int             n_in_row = 0;
    /** The current row's text (rank 0). */
    std::string                           line;
    std::vector<std::string>              header_from_file;
    bool                                  header_written = false;
    std::ofstream                         file;
    std::chrono::steady_clock::time_point last_flush;
  };
} // namespace vofdem
