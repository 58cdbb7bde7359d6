// Sums of doubles that do not depend on the order of the terms or on the number of ranks.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

namespace vofdem
{
  /**
   * An exact accumulator: every double is added without rounding into a
   * fixed-point number that spans the whole double range, so the sum is the
   * same bit for bit in any order, on any number of ranks, and after a restart
   * (when particles come back in another order). Statistics use it. An add
   * costs a few integer operations.
   */
  class ExactSum
  {
  public:
    void
    add(const double x);

    ExactSum &
    operator+=(const double x)
    {
      add(x);
      return *this;
    }

    /** The sum, rounded to double (a deterministic function of the exact sum). */
    double
    value() const;

    /** Sum `sums` over all ranks of `comm`, in place (collective). */
    static void
    reduce(std::vector<ExactSum> &sums, const MPI_Comm comm);

  private:
    /** Propagate carries so that every chunk but the last holds 32 bits. */
    void
    normalize();

    // Chunk k holds the bits 32 k ... 32 k + 31 above 2^-1074 (with room for
    // carries in the upper half of each int64).
    static constexpr int               n_chunks = 68;
    std::array<std::int64_t, n_chunks> chunks{};
    unsigned int                       n_since_normalize = 0;
    std::int64_t                       n_non_finite      = 0;
  };
} // namespace vofdem
