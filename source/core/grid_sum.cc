// Order- and partition-independent sums on a grid set by the largest term.
#include <vofdem/core/grid_sum.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace vofdem
{
  namespace
  {
    // Terms are scaled by 2^scale_exponent so that |a| < 2^80, then split exactly
    // into a = high 2^50 + remainder with |high| < 2^30 and |remainder| < 2^50; the
    // remainder is truncated to an integer. Remainders are carried into `high`
    // every 2^12 terms, so that their sum stays below 2^62.
    constexpr int         top_bit = 80;
    constexpr std::size_t block   = 4096;

    struct Partial
    {
      std::int64_t high = 0, low = 0;
    };

    Partial
    grid_sum(const std::vector<double> &x, const double scale_1, const double scale_2)
    {
      Partial           p;
      const std::size_t n = x.size();
      for (std::size_t begin = 0; begin < n; begin += block)
        {
          const std::size_t end  = std::min(n, begin + block);
          std::int64_t      high = 0, low = 0;
          for (std::size_t i = begin; i < end; ++i)
            {
              // Multiplying by powers of two is exact here (|a| < 2^80; a term
              // that would underflow is far below the grid and truncates to 0).
              const double       a = (x[i] * scale_1) * scale_2;
              const std::int64_t h = static_cast<std::int64_t>(a * 0x1p-50);
              // exact: a multiple of a's last bit, below 2^50 in magnitude
              low += static_cast<std::int64_t>(a - static_cast<double>(h) * 0x1p50);
              high += h;
            }
          // carry the remainders: low = carry 2^50 + rest with 0 <= rest < 2^50
          p.low += low;
          const std::int64_t carry = p.low >> 50;
          p.high += high + carry;
          p.low -= carry * (std::int64_t(1) << 50);
        }
      return p;
    }
  } // namespace



  void
  GridSums::reduce(const MPI_Comm comm)
  {
    const unsigned int n_sets = sets.size();
    int                n_ranks;
    MPI_Comm_size(comm, &n_ranks);

    // The largest |term| of each set (inf if a term is not finite), over all ranks.
    std::vector<double> largest(n_sets, 0.);
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        double m      = 0;
        bool   finite = true;
        for (const double x : sets[k])
          {
            const double a = std::abs(x);
            m              = a > m ? a : m;
            finite &= a <= std::numeric_limits<double>::max(); // false for NaN
          }
        largest[k] = finite ? m : std::numeric_limits<double>::infinity();
      }
    if (n_ranks > 1)
      MPI_Allreduce(MPI_IN_PLACE, largest.data(), n_sets, MPI_DOUBLE, MPI_MAX, comm);

    std::vector<std::int64_t> partial(2 * n_sets, 0);
    // The scale 2^s of each set as two factors 2^s1 2^s2, so that neither
    // overflows (s reaches 1154 for subnormal terms).
    std::vector<std::array<int, 2>> scale(n_sets, {{0, 0}});
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        if (largest[k] == 0 || !std::isfinite(largest[k]))
          continue;
        // largest = f 2^e with f in [0.5, 1): scaled below 2^top_bit
        int e;
        std::frexp(largest[k], &e);
        scale[k][0] = (top_bit - e) / 2;
        scale[k][1] = top_bit - e - scale[k][0];
        const Partial p =
          grid_sum(sets[k], std::ldexp(1., scale[k][0]), std::ldexp(1., scale[k][1]));
        partial[2 * k]     = p.high;
        partial[2 * k + 1] = p.low;
      }
    if (n_ranks > 1)
      MPI_Allreduce(MPI_IN_PLACE, partial.data(), partial.size(), MPI_INT64_T, MPI_SUM, comm);

    largest_terms = largest;
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        if (!std::isfinite(largest[k]))
          values[k] = std::nan("");
        else if (largest[k] == 0)
          values[k] = 0;
        else
          {
            // high 2^50 + low (each exact in a double for fewer than 2^23 terms:
            // then one rounding), then powers of two
            const double scaled = static_cast<double>(partial[2 * k]) * 0x1p50 +
                                  static_cast<double>(partial[2 * k + 1]);
            values[k] = (scaled * std::ldexp(1., -scale[k][0])) * std::ldexp(1., -scale[k][1]);
          }
      }
  }
} // namespace vofdem
