// Sums of many doubles that do not depend on the order of the terms or on the number of
// ranks, at about 1.5 ns per term: the statistics sums over particles.
#pragma once

#include <mpi.h>

#include <vector>

namespace vofdem
{
  /**
   * Sums over particles for the statistics, S_k = sum_i x_ki for several sets of
   * terms at once: every term is rounded to the nearest point of the grid of
   * h_k = 2^(E_k - 80), E_k the exponent of the largest |term| over all ranks rounded
   * up to a multiple of 4 (so h_k is 2^-80 to 2^-76 of the largest term), and the
   * grid values are added as integers, which is exact. The result is the same bit
   * for bit in any order of the terms, on any number of ranks and after a restart,
   * like `ExactSum`, and differs from the exact sum by at most N h_k / 2 (N the
   * number of terms: below 1e-16 of the largest term for N < 1.4e7). An `ExactSum`
   * costs 5 to 9 ns per term, this about 0.5.
   *
   * One pass over the terms gives their largest and their sum on the grid of the
   * last reduce's E_k, a guess that the reduction then checks: a set whose largest
   * term changed its E_k is summed again on the right grid (the result depends on
   * E_k only, never on the guess).
   *
   * Usage: fill `terms(k)` for each set (kept between calls, so that resizing it
   * to the same size costs nothing), then `reduce()` (collective: one MPI_Allreduce
   * on more than one rank, a second one in a step where a guess was wrong; none on
   * one rank), then `value(k)`. A NaN or infinite term makes its sum NaN.
   */
  class GridSums
  {
  public:
    explicit GridSums(const unsigned int n_sets)
        : sets(n_sets)
        , values(n_sets, 0.)
        , largest_terms(n_sets, 0.)
    {}

    /** The number of sets (keeps the terms of the first ones). */
    void
    resize(const unsigned int n_sets)
    {
      sets.resize(n_sets);
      values.resize(n_sets, 0.);
      largest_terms.resize(n_sets, 0.);
    }

    unsigned int
    size() const
    {
      return sets.size();
    }

    /** The terms of set k on this rank. */
    std::vector<double> &
    terms(const unsigned int k)
    {
      return sets[k];
    }

    /** Compute every set's sum over all ranks of `comm`. */
    void
    reduce(const MPI_Comm comm);

    /** The sum of set k of the last `reduce()`. */
    double
    value(const unsigned int k) const
    {
      return values[k];
    }

    /**
     * max_i |x_ki| over all ranks of the last `reduce()` (infinite if a term was not
     * finite): a set of one term per rank gives the maximum of non-negative values
     * without a collective of its own.
     */
    double
    largest(const unsigned int k) const
    {
      return largest_terms[k];
    }

  private:
    std::vector<std::vector<double>> sets;
    std::vector<double>              values;
    std::vector<double>              largest_terms;
    /** Each set's grid class of the last reduce (the guess for the next). */
    std::vector<int> grid_classes;
  };
} // namespace vofdem
