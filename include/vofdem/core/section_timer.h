// Wall time per named section of a run, cheap enough for the sections of every time step.
#pragma once

#include <mpi.h>

#include <chrono>
#include <ostream>
#include <string>
#include <vector>

namespace vofdem
{
  /**
   * Accumulates the wall time and the number of calls of named sections; the
   * table at the end of a run gives each section's minimum, mean and maximum
   * over the ranks (the layout of deal.II's TimerOutput wall-time statistics).
   *
   * Why not TimerOutput: its every enter and leave measures the CPU time too
   * (getrusage, a system call) and builds a std::string key for a map lookup
   * (an allocation for names beyond 15 characters); a DEM step enters five
   * sections, and at 2 500 grains a rank that was 2-3 % of the step. Here a
   * section is found by the address of its name (a string literal, so one
   * address per call site) among the few known ones, and timed with
   * steady_clock (no system call).
   *
   * Sections may nest; each keeps its own time. A name must be a string
   * that lives as long as the timer (a literal).
   */
  class SectionTimer
  {
  public:
    SectionTimer();

    /** Times the section of `name` from construction to destruction. */
    class Scope
    {
    public:
      // (out of line: inlined, the timer's code changed how the compiler laid out
      // the DEM's force loops around it, measurably slower)
      Scope(SectionTimer &timer, const char *name);

      ~Scope();

      Scope(const Scope &) = delete;
      Scope &
      operator=(const Scope &) = delete;

    private:
      SectionTimer                               &timer;
      const unsigned int                          index;
      const std::chrono::steady_clock::time_point start;
    };

    /**
     * Print the table on rank 0 of `comm` (collective: the ranks may know
     * different sections; a section a rank never entered counts 0 s there).
     */
    void
    print_wall_time_statistics(const MPI_Comm comm, std::ostream &out) const;

  private:
    unsigned int
    find(const char *name)
    {
      for (unsigned int i = 0; i < keys.size(); ++i)
        if (keys[i] == name)
          return index_of_key[i];
      return add_key(name);
    }

    unsigned int
    add_key(const char *name);

    void
    add(const unsigned int index, const std::chrono::steady_clock::duration d)
    {
      time[index] += d;
      ++calls[index];
    }

    std::chrono::steady_clock::time_point            created;
    std::vector<const char *>                        keys;
    std::vector<unsigned int>                        index_of_key;
    std::vector<std::string>                         names;
    std::vector<std::chrono::steady_clock::duration> time;
    std::vector<unsigned long long>                  calls;
  };
} // namespace vofdem
