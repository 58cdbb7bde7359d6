// Sums of doubles that do not depend on the order of the terms or on the number of ranks.
#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>
#include <cstring>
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
    add(const double x); // inline, below: statistics call it per particle and step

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
  inline void
  ExactSum::add(const double x)
  {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof(bits));
    const std::uint64_t biased_exponent = (bits >> 52) & 0x7ff;
    std::uint64_t       mantissa        = bits & ((std::uint64_t(1) << 52) - 1);
    if (biased_exponent == 0x7ff)
      {
        ++n_non_finite; // the sum is NaN: statistics then stop the run
        return;
      }
    // |x| = mantissa 2^(position - 1074), exactly; subnormals (and zero) have position 0.
    unsigned int position = 0;
    if (biased_exponent > 0)
      {
        mantissa |= std::uint64_t(1) << 52;
        position = static_cast<unsigned int>(biased_exponent) - 1;
      }
    const unsigned int k     = position / 32;
    const unsigned int shift = position % 32;
    // The 85-bit number mantissa * 2^shift in three 32-bit chunks (without a branch:
    // mantissa < 2^53, so (mantissa >> 1) >> (63 - shift) is 0 for shift = 0).
    const std::uint64_t mask   = 0xffffffffu;
    const std::uint64_t low    = (mantissa << shift) & mask;
    const std::uint64_t middle = (mantissa >> (32 - shift)) & mask;
    const std::uint64_t high   = (mantissa >> 1) >> (63 - shift);
    // negate without a multiply: (v ^ s) - s with s = 0 or -1
    const std::int64_t s = -static_cast<std::int64_t>(bits >> 63);
    chunks[k] += (static_cast<std::int64_t>(low) ^ s) - s;
    chunks[k + 1] += (static_cast<std::int64_t>(middle) ^ s) - s;
    chunks[k + 2] += (static_cast<std::int64_t>(high) ^ s) - s;
    if (++n_since_normalize == (1u << 30))
      normalize();
  }
} // namespace vofdem
