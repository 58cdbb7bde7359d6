// GridSums: the same bits in any order and on any number of ranks, within N h of the
// exact sum (h at most 2^-76 of the largest term).
#include <deal.II/base/mpi.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/grid_sum.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using vofdem::ExactSum;
using vofdem::GridSums;

double
grid_sum_of(const std::vector<double> &terms, const MPI_Comm comm = MPI_COMM_SELF)
{
  GridSums s(1);
  s.terms(0) = terms;
  s.reduce(comm);
  return s.value(0);
}

double
exact_sum_of(const std::vector<double> &terms)
{
  ExactSum s;
  for (const double x : terms)
    s += x;
  return s.value();
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm    = MPI_COMM_WORLD;
  const unsigned int                       rank    = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned int                       n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  if (rank != 0)
    if (std::freopen("/dev/null", "w", stdout) == nullptr)
      return 1;

  // Small cases, exact on the grid.
  std::printf("integers: %.17g\n", grid_sum_of({1, 2, 3, -4.5}));
  std::printf("empty and zeros: %g %g\n", grid_sum_of({}), grid_sum_of({0., -0., 0.}));
  std::printf("negative: %.17g\n", grid_sum_of({-1.5, -2.25}));
  std::printf("cancellation within 2^79: %.17g (plain: %.17g)\n",
              grid_sum_of({1e16, 1, -1e16}),
              1e16 + 1 - 1e16);
  std::printf("below the grid of the largest term: %.17g\n", grid_sum_of({1, 1e-30, -1}));
  std::printf("largest and smallest doubles: %a %a\n",
              grid_sum_of({1.7e308, 1.5e308, -1.6e308}),
              grid_sum_of({5e-324, 5e-324, 1e-323}));
  std::printf("nan and inf: %s %s %s\n",
              std::isnan(grid_sum_of({1., NAN})) ? "nan" : "finite",
              std::isnan(grid_sum_of({NAN, 1.})) ? "nan" : "finite",
              std::isnan(grid_sum_of({1., -INFINITY})) ? "nan" : "finite");

  // 10^6 terms of 12 decades: any order gives the same bits, within N h of exact.
  std::mt19937_64                        rng(42);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::vector<double>                    terms(1000000);
  for (auto &x : terms)
    x = uniform(rng) * std::pow(10., 6 * uniform(rng));
  const double forward = grid_sum_of(terms);
  std::reverse(terms.begin(), terms.end());
  const double backward = grid_sum_of(terms);
  std::shuffle(terms.begin(), terms.end(), rng);
  const double shuffled = grid_sum_of(terms);
  std::printf("orders agree bit for bit: %s\n",
              forward == backward && forward == shuffled ? "yes" : "no");
  double largest = 0;
  for (const double x : terms)
    largest = std::max(largest, std::abs(x));
  const double exact = exact_sum_of(terms);
  const double bound = terms.size() * std::ldexp(largest, -76);
  std::printf("within N h of the exact sum: %s (difference %.1e of the bound)\n",
              std::abs(forward - exact) <= bound + std::abs(exact) * 0x1p-52 ? "yes" : "no",
              std::abs(forward - exact) / bound);
  // all-positive terms (kinetic energies): the rounded exact sum, bit for bit
  std::vector<double> positive(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i)
    positive[i] = terms[i] * terms[i];
  std::printf("positive terms equal the rounded exact sum: %s\n",
              grid_sum_of(positive) == exact_sum_of(positive) ? "yes" : "no");

  // Several sets at once, split over the ranks: the same bits as the serial sum.
  GridSums split(2);
  for (unsigned int i = rank; i < terms.size(); i += n_ranks)
    {
      split.terms(0).push_back(terms[i]);
      split.terms(1).push_back(positive[i]);
    }
  split.reduce(comm);
  std::printf("reduced over %u rank(s) equals serial: %s %s\n",
              n_ranks,
              split.value(0) == forward ? "yes" : "no",
              split.value(1) == grid_sum_of(positive) ? "yes" : "no");
  // a second reduce of the same terms gives the same sums
  const double again = split.value(1);
  split.reduce(comm);
  std::printf("terms kept by reduce: %s\n", split.value(1) == again ? "yes" : "no");

  // The grid of the last reduce is a guess for the next: a largest term that moved to
  // another grid (1e6 times larger, then 1e12 times smaller, then back) gives the
  // same bits as a fresh reduce of the same terms.
  bool same = true;
  for (const double factor : {1e6, 1e-12, 1e6, 1., 3.})
    {
      for (auto *set : {&split.terms(0), &split.terms(1)})
        for (double &x : *set)
          x *= factor;
      split.reduce(comm);
      GridSums fresh(2);
      fresh.terms(0) = split.terms(0);
      fresh.terms(1) = split.terms(1);
      fresh.reduce(comm);
      same = same && split.value(0) == fresh.value(0) && split.value(1) == fresh.value(1) &&
             split.largest(0) == fresh.largest(0);
    }
  std::printf("a changed grid gives the bits of a fresh reduce: %s\n", same ? "yes" : "no");

  // Many sets in one reduction (MPI may cut a long buffer into pieces; a set's
  // maximum and sums stay together): each equals its serial sum over all ranks' terms.
  const unsigned int n_many = 3000;
  GridSums           many(n_many);
  for (unsigned int k = 0; k < n_many; ++k)
    many.terms(k) = {0.1 * (k + rank), -1. * k};
  many.reduce(comm);
  bool all_equal = true;
  for (unsigned int k = 0; k < n_many; ++k)
    {
      std::vector<double> serial;
      for (unsigned int r = 0; r < n_ranks; ++r)
        serial.insert(serial.end(), {0.1 * (k + r), -1. * k});
      GridSums one(1);
      one.terms(0) = serial;
      one.reduce(MPI_COMM_SELF);
      all_equal = all_equal && many.value(k) == one.value(0) && many.largest(k) == one.largest(0);
    }
  std::printf("%u sets in one reduction equal their serial sums: %s\n",
              n_many,
              all_equal ? "yes" : "no");
  return 0;
}
