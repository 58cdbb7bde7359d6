// Order- and partition-independent sums on a grid set by the largest term.
#include <vofdem/core/grid_sum.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace vofdem
{
  namespace
  {
    // Terms are scaled by 2^(top_bit - E) (E the set's grid class, below) so that
    // |a| < 2^80, then split exactly into a = high 2^50 + remainder with |high| < 2^30
    // and |remainder| < 2^50; the remainder is truncated to an integer. Remainders are
    // carried into `high` every 2^12 terms, so that their sum stays below 2^62.
    constexpr int         top_bit = 80;
    constexpr std::size_t block   = 4096;
    // The grid class of a largest term f 2^e (f in [0.5, 1)): e rounded up to a
    // multiple of this, so that the grid of a step is most often that of the last.
    constexpr int class_width = 4;
    // no class: the set's largest term was 0 or not finite
    constexpr int no_class = std::numeric_limits<int>::min();

    int
    class_of(const double largest)
    {
      if (largest == 0 || !std::isfinite(largest))
        return no_class;
      int e;
      std::frexp(largest, &e);
      // (e is in [-1073, 1024]: the division of a positive number rounds up)
      return e > 0 ? class_width * ((e + class_width - 1) / class_width) :
                     -class_width * ((-e) / class_width);
    }

    // 2^(top_bit - E) as two factors that neither overflow nor underflow
    // (the exponent reaches 1153 for subnormal terms).
    std::array<double, 2>
    scale_of(const int grid_class)
    {
      const int s = top_bit - grid_class;
      return {{std::ldexp(1., s / 2), std::ldexp(1., s - s / 2)}};
    }

    struct Partial
    {
      std::int64_t high = 0, low = 0;
    };

    // The sum of the terms on the grid of `grid_class`, and their largest |term|
    // (infinite if one is not finite). A term beyond the grid's range (the class
    // was a guess, and wrong) is clamped: its sum is then discarded, but no
    // conversion or sum overflows.
    Partial
    grid_sum(const std::vector<double> &x, const int grid_class, double &largest)
    {
      const auto        scale = scale_of(grid_class);
      Partial           p;
      double            m      = 0;
      bool              finite = true;
      const std::size_t n      = x.size();
      for (std::size_t begin = 0; begin < n; begin += block)
        {
          const std::size_t end  = std::min(n, begin + block);
          std::int64_t      high = 0, low = 0;
          for (std::size_t i = begin; i < end; ++i)
            {
              const double b = std::abs(x[i]);
              m              = b > m ? b : m;
              finite &= b <= std::numeric_limits<double>::max(); // false for NaN
              // Multiplying by powers of two is exact here (|a| < 2^80; a term
              // that would underflow is far below the grid and truncates to 0).
              // (max(-c, a) is -c for a NaN)
              const double a = std::min(0x1p90, std::max(-0x1p90, (x[i] * scale[0]) * scale[1]));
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
      largest = finite ? m : std::numeric_limits<double>::infinity();
      return p;
    }

    double
    largest_of(const std::vector<double> &x)
    {
      double m      = 0;
      bool   finite = true;
      for (const double t : x)
        {
          const double b = std::abs(t);
          m              = b > m ? b : m;
          finite &= b <= std::numeric_limits<double>::max();
        }
      return finite ? m : std::numeric_limits<double>::infinity();
    }

    // The reduction of [largest terms (as the bits of non-negative doubles, which
    // order like the doubles), partial sums (high, low)] in one MPI_Allreduce:
    // maxima of the first third, sums of the rest.
    void
    combine(void *in, void *inout, int *length, MPI_Datatype *)
    {
      const auto *a = static_cast<const std::int64_t *>(in);
      auto       *b = static_cast<std::int64_t *>(inout);
      const int   n = *length / 3;
      for (int i = 0; i < n; ++i)
        b[i] = std::max(a[i], b[i]);
      for (int i = n; i < 3 * n; ++i)
        b[i] += a[i];
    }

    MPI_Op
    combine_op()
    {
      static MPI_Op op = [] {
        MPI_Op o;
        MPI_Op_create(&combine, 1, &o);
        return o;
      }();
      return op;
    }
  } // namespace



  void
  GridSums::reduce(const MPI_Comm comm)
  {
    const unsigned int n_sets = sets.size();
    int                n_ranks;
    MPI_Comm_size(comm, &n_ranks);
    grid_classes.resize(n_sets, no_class);

    // One pass over each set's terms: the largest term and the sum on the grid of
    // the last reduce's class (a guess, right unless the largest term over all
    // ranks changed its class). The grid depends only on the largest term over
    // all ranks, so that the sums do not depend on the guess, nor on the ranks.
    std::vector<std::int64_t> buffer(3 * n_sets, 0);
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        double largest;
        if (grid_classes[k] != no_class)
          {
            const Partial p            = grid_sum(sets[k], grid_classes[k], largest);
            buffer[n_sets + 2 * k]     = p.high;
            buffer[n_sets + 2 * k + 1] = p.low;
          }
        else
          largest = largest_of(sets[k]);
        std::memcpy(&buffer[k], &largest, sizeof(double));
      }
    if (n_ranks > 1)
      MPI_Allreduce(MPI_IN_PLACE, buffer.data(), buffer.size(), MPI_INT64_T, combine_op(), comm);

    // The sets whose guess was wrong: their sums on the right grid, in one more reduction.
    largest_terms.resize(n_sets);
    std::vector<unsigned int> again;
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        std::memcpy(&largest_terms[k], &buffer[k], sizeof(double));
        const int right = class_of(largest_terms[k]);
        if (right != grid_classes[k] && right != no_class)
          again.push_back(k);
        grid_classes[k] = right;
      }
    if (!again.empty())
      {
        std::vector<std::int64_t> partial(2 * again.size());
        for (unsigned int i = 0; i < again.size(); ++i)
          {
            double        unused;
            const Partial p    = grid_sum(sets[again[i]], grid_classes[again[i]], unused);
            partial[2 * i]     = p.high;
            partial[2 * i + 1] = p.low;
          }
        if (n_ranks > 1)
          MPI_Allreduce(MPI_IN_PLACE, partial.data(), partial.size(), MPI_INT64_T, MPI_SUM, comm);
        for (unsigned int i = 0; i < again.size(); ++i)
          {
            buffer[n_sets + 2 * again[i]]     = partial[2 * i];
            buffer[n_sets + 2 * again[i] + 1] = partial[2 * i + 1];
          }
      }

    for (unsigned int k = 0; k < n_sets; ++k)
      {
        if (!std::isfinite(largest_terms[k]))
          values[k] = std::nan("");
        else if (largest_terms[k] == 0)
          values[k] = 0;
        else
          {
            // high 2^50 + low (each exact in a double for fewer than 2^23 terms:
            // then one rounding), then powers of two
            const double scaled = static_cast<double>(buffer[n_sets + 2 * k]) * 0x1p50 +
                                  static_cast<double>(buffer[n_sets + 2 * k + 1]);
            const auto scale = scale_of(grid_classes[k]);
            values[k]        = (scaled / scale[0]) / scale[1];
          }
      }
  }
} // namespace vofdem
