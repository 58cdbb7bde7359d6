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
    // |a| < 2^80, then rounded to integers in two pieces, high 2^50 + remainder with
    // |high| < 2^30 and |remainder| <= 2^49. Remainders are carried into `high`
    // every 2^12 terms, so that their sum stays below 2^62.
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

    // Four doubles and four int64 as GCC vectors (a C cast between them keeps the
    // bits): one kernel, compiled for AVX2
    // and for plain x86-64 (SSE2, as two halves) by target_clones, chosen at load.
    using Doubles = double __attribute__((vector_size(32)));
    using Ints    = std::int64_t __attribute__((vector_size(32)));

    // The sum of the terms on the grid of `grid_class`, and their largest |term|
    // (infinite if one is not finite). A term beyond the grid's range (the class
    // was a guess, and wrong) is clamped: its sum is then discarded, but no
    // conversion or sum overflows.
    //
    // Each term a (scaled, |a| < 2^90) is rounded to the nearest integer in two
    // exact pieces, a = high 2^50 + r with high = round(a 2^-50) and |r| <= 2^49,
    // then round(r): both roundings add 1.5 2^52, whose last place is 1, and the
    // integer is the difference of the bits (x86-64 before AVX-512 has no vector
    // conversion to int64). Every operation is exact or one correctly rounded
    // IEEE operation, so both clones give the same bits.
    __attribute__((target_clones("avx2", "default"))) void
    grid_sum_kernel(const double     *data,
                    const std::size_t n,
                    const double      scale_0,
                    const double      scale_1,
                    std::int64_t     &high_sum,
                    std::int64_t     &low_sum,
                    double           &largest,
                    bool             &finite)
    {
      const Doubles s0         = {scale_0, scale_0, scale_0, scale_0};
      const Doubles s1         = {scale_1, scale_1, scale_1, scale_1};
      const Doubles limit      = {0x1p90, 0x1p90, 0x1p90, 0x1p90};
      const Doubles magic      = {0x1.8p52, 0x1.8p52, 0x1.8p52, 0x1.8p52};
      const Ints    magic_bits = (Ints)(magic);
      const Doubles down       = {0x1p-50, 0x1p-50, 0x1p-50, 0x1p-50};
      const Doubles up         = {0x1p50, 0x1p50, 0x1p50, 0x1p50};
      const Ints    no_sign    = {0x7fffffffffffffffLL,
                                  0x7fffffffffffffffLL,
                                  0x7fffffffffffffffLL,
                                  0x7fffffffffffffffLL};
      Doubles       m          = {0, 0, 0, 0};
      Ints          nan        = {0, 0, 0, 0};
      Ints          high_total = {0, 0, 0, 0}, low_total = {0, 0, 0, 0};
      for (std::size_t begin = 0; begin < n; begin += block)
        {
          const std::size_t end  = std::min(n, begin + block);
          Ints              high = {0, 0, 0, 0}, low = {0, 0, 0, 0};
          for (std::size_t i = begin; i < end; i += 4)
            {
              Doubles t = {0, 0, 0, 0};
              if (i + 4 <= end)
                std::memcpy(&t, data + i, sizeof(t));
              else
                for (unsigned int j = 0; j < 4; ++j)
                  t[j] = i + j < end ? data[i + j] : 0.; // (a 0 adds 0)
              const Doubles b  = (Doubles)((Ints)(t)&no_sign);
              m                = b > m ? b : m;
              nan              = nan | (b != b);
              Doubles a        = (t * s0) * s1;
              a                = a > -limit ? a : -limit; // (-limit for a NaN)
              a                = a < limit ? a : limit;
              const Doubles hm = a * down + magic;
              const Doubles r  = a - (hm - magic) * up;
              const Doubles rm = r + magic;
              high += (Ints)(hm)-magic_bits;
              low += (Ints)(rm)-magic_bits;
            }
          // carry the remainders of the block: low = carry 2^50 + rest, 0 <= rest < 2^50
          high_total += high;
          low_total += low;
          for (unsigned int j = 0; j < 4; ++j)
            {
              const std::int64_t carry = low_total[j] >> 50;
              high_total[j] += carry;
              low_total[j] -= carry * (std::int64_t(1) << 50);
            }
        }
      high_sum = high_total[0] + high_total[1] + high_total[2] + high_total[3];
      low_sum  = low_total[0] + low_total[1] + low_total[2] + low_total[3];
      largest  = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
      finite =
        (nan[0] | nan[1] | nan[2] | nan[3]) == 0 && largest <= std::numeric_limits<double>::max();
    }

    Partial
    grid_sum(const std::vector<double> &x, const int grid_class, double &largest)
    {
      const auto scale = scale_of(grid_class);
      Partial    p;
      bool       finite;
      grid_sum_kernel(x.data(), x.size(), scale[0], scale[1], p.high, p.low, largest, finite);
      if (!finite)
        largest = std::numeric_limits<double>::infinity();
      return p;
    }

    // The reduction of each set's (largest term as the bits of a non-negative double,
    // which order like the doubles; partial sum high; low) in one MPI_Allreduce: the
    // maximum of the first, the sums of the others. One element of the datatype per
    // set, so that however MPI splits the buffer an element stays whole.
    void
    combine(void *in, void *inout, int *length, MPI_Datatype *)
    {
      const auto *a = static_cast<const std::int64_t *>(in);
      auto       *b = static_cast<std::int64_t *>(inout);
      for (int i = 0; i < *length; ++i, a += 3, b += 3)
        {
          b[0] = std::max(a[0], b[0]);
          b[1] += a[1];
          b[2] += a[2];
        }
    }

    struct Reduction
    {
      MPI_Datatype type;
      MPI_Op       op;
    };

    // (created at the first reduce and never freed: they live until MPI_Finalize)
    const Reduction &
    reduction()
    {
      static const Reduction r = [] {
        Reduction x;
        MPI_Type_contiguous(3, MPI_INT64_T, &x.type);
        MPI_Type_commit(&x.type);
        MPI_Op_create(&combine, 1, &x.op);
        return x;
      }();
      return r;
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
    // per set: the largest term's bits, high, low
    // (without a last class, any class serves as the guess: 0)
    std::vector<std::int64_t> buffer(3 * n_sets, 0);
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        if (grid_classes[k] == no_class)
          grid_classes[k] = 0;
        double        largest;
        const Partial p   = grid_sum(sets[k], grid_classes[k], largest);
        buffer[3 * k + 1] = p.high;
        buffer[3 * k + 2] = p.low;
        std::memcpy(&buffer[3 * k], &largest, sizeof(double));
      }
    if (n_ranks > 1)
      MPI_Allreduce(MPI_IN_PLACE, buffer.data(), n_sets, reduction().type, reduction().op, comm);

    // The sets whose guess was wrong: their sums on the right grid, in one more reduction.
    largest_terms.resize(n_sets);
    std::vector<unsigned int> again;
    for (unsigned int k = 0; k < n_sets; ++k)
      {
        std::memcpy(&largest_terms[k], &buffer[3 * k], sizeof(double));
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
            buffer[3 * again[i] + 1] = partial[2 * i];
            buffer[3 * again[i] + 2] = partial[2 * i + 1];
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
            const double scaled = static_cast<double>(buffer[3 * k + 1]) * 0x1p50 +
                                  static_cast<double>(buffer[3 * k + 2]);
            const auto scale = scale_of(grid_classes[k]);
            values[k]        = (scaled / scale[0]) / scale[1];
          }
      }
  }
} // namespace vofdem
