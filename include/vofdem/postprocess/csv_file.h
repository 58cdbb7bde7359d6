// A CSV file of a postprocessor, one row per point and output time, that a resumed run
// continues; the state of a postprocessor's numbers.
#pragma once

#include <mpi.h>

#include <fstream>
#include <string>
#include <vector>

namespace vofdem
{
  /**
   * A table whose first column is the time: rank 0 writes it, the other ranks hold
   * nothing. Opened for a new run it starts with the header; opened on resume it keeps
   * the earlier run's rows up to a time and appends after them, so that a run in parts
   * writes the file that one run writes.
   */
  class CsvFile
  {
  public:
    /**
     * Collective. `keep_until_time` < 0: start the file anew. Otherwise keep the rows
     * whose time is at most `keep_until_time` (compared as written, with the same 15
     * significant digits: a row of that time is kept however the digits round); the
     * header must be `header` (else the scene was changed: InputError).
     */
    void
    open(const MPI_Comm     comm,
         const std::string &filename,
         const std::string &header,
         const double       keep_until_time);

    /** Rank 0: append one row, `time` followed by `rest` (already comma-separated, with
        its leading comma). */
    void
    add_row(const double time, const std::string &rest);

    /** Rank 0: write what is held back (after each output time). */
    void
    flush();

  private:
    std::ofstream file;
  };

  /** `value` with 15 significant digits, as statistics.csv writes its doubles. */
  std::string
  csv_number(const double value);

  /** The numbers a postprocessor's statistics columns repeat, as its save_state(): in
      hexfloat, so that a resumed run repeats them bit for bit. */
  std::string
  save_numbers(const std::vector<double> &values);

  /** The numbers of save_numbers(). */
  std::vector<double>
  load_numbers(const std::string &state);
} // namespace vofdem
