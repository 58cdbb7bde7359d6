// The solve of Zanke's eq. 9 over the whole range and the statistics of the counter-based
// normal numbers n (include/vofdem/coupling/zanke.h). Each line says its bound and ok or
// FAILED; the program fails if any line fails.
//  - Convergence: u_r = 0 to 5 m/s (401 values) x d = 0.1 to 10 mm (101, log-spaced) in water
//    and in air (nu = 1.0018e-6, 1.5e-5 m^2/s), plus 1e5 values of Re_r in [0.09, 0.12] around
//    the dip of u_r/u* (k_s+ = 0.117-0.119): every solve converges, the residual
//    |H|/Re_r <= 1e-14, at most 20 iterations.
//  - n: mean, variance and lag-1 correlation of 1e5 successive draws of one grain, and the
//    correlation of n between neighbouring ids (1e5 pairs, one draw) and between a grain's n
//    of two seeds. Bounds: 4 standard deviations of the estimate for N = 1e5 samples of
//    N(0, 1): |mean| <= 4/sqrt(N) = 0.0126, |variance - 1| <= 4 sqrt(2/N) = 0.0179,
//    |correlation| <= 4/sqrt(N) = 0.0126 (a failure by chance: 6e-5 a check).
#include <vofdem/coupling/zanke.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace vofdem;

namespace
{
  bool ok = true;

  void
  check(const char *what, const double value, const double bound)
  {
    const bool good = std::abs(value) <= bound;
    std::printf("%-52s %.4e  bound %.4e  %s\n", what, value, bound, good ? "ok" : "FAILED");
    ok = ok && good;
  }

  double
  correlation(const std::vector<double> &a, const std::vector<double> &b)
  {
    double ma = 0, mb = 0;
    for (unsigned int i = 0; i < a.size(); ++i)
      {
        ma += a[i];
        mb += b[i];
      }
    ma /= a.size();
    mb /= b.size();
    double sab = 0, saa = 0, sbb = 0;
    for (unsigned int i = 0; i < a.size(); ++i)
      {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
      }
    return sab / std::sqrt(saa * sbb);
  }
} // namespace

int
main()
{
  unsigned int solves = 0, failures = 0, iterations = 0;
  double       residual = 0;
  const auto   solve    = [&](const double re) {
    const auto r = Zanke::roughness_reynolds(re);
    ++solves;
    failures += !r.converged;
    iterations = std::max(iterations, r.iterations);
    if (re > 0)
      residual = std::max(residual, std::abs(r.ks * Zanke::velocity_ratio(r.ks) - re) / re);
  };
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 100; ++j)
      for (const double nu : {1.0e-3 / 998.2, 1.5e-5})
        solve(5.0 * i / 400 * 1e-4 * std::pow(100., j / 100.) / nu);
  for (int i = 0; i < 100000; ++i)
    solve(0.09 + 0.03 * i / 100000.);
  std::printf("eq. 9 solves: %u\n", solves);
  check("solves that did not converge", failures, 0);
  check("largest residual |H|/Re_r", residual, 1e-14);
  check("most iterations of one solve", iterations, 20);

  const unsigned int  N = 100000;
  std::vector<double> a(N), b(N), c(N), e(N);
  for (unsigned int k = 0; k < N; ++k)
    a[k] = CounterRandom::normal(1, 12345, k);
  double mean = 0, var = 0;
  for (const double x : a)
    mean += x;
  mean /= N;
  for (const double x : a)
    var += (x - mean) * (x - mean);
  var /= N - 1;
  check("mean of one grain's draws", mean, 4 / std::sqrt(N));
  check("variance - 1 of one grain's draws", var - 1, 4 * std::sqrt(2. / N));
  std::vector<double> a0(a.begin(), a.end() - 1), a1(a.begin() + 1, a.end());
  check("lag-1 correlation of one grain's draws", correlation(a0, a1), 4 / std::sqrt(N - 1.));
  for (unsigned int i = 0; i < N; ++i)
    {
      b[i] = CounterRandom::normal(1, i, 5);
      c[i] = CounterRandom::normal(1, i + 1, 5);
      e[i] = CounterRandom::normal(2, i, 5);
    }
  check("correlation of neighbouring ids (same draw)", correlation(b, c), 4 / std::sqrt(N));
  check("correlation of seeds 1 and 2 (same id, draw)", correlation(b, e), 4 / std::sqrt(N));
  double mb = 0;
  for (const double x : b)
    mb += x;
  check("mean over ids (one draw)", mb / N, 4 / std::sqrt(N));
  return ok ? 0 : 1;
}
