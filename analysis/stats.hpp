#pragma once
// Interval estimates for podia reproduce's verdicts (docs/reproduce.md). All deterministic:
// the bootstrap draws from a seeded SplitMix64, so a report is the same on every run.
//   Wilson (fraction k / n):  centre (p + z^2/2n) / (1 + z^2/n),
//                             half-width z sqrt(p(1-p)/n + z^2/4n^2) / (1 + z^2/n)
//   Newcombe (p1 - p2):       lo = d - sqrt((p1 - l1)^2 + (u2 - p2)^2),
//                             hi = d + sqrt((u1 - p1)^2 + (p2 - l2)^2)   (Wilson l, u of each)
//   regression slope:         b +- t_{n-2} se(b),  se(b) = sqrt(SS_res / (n - 2) / S_xx)
//   Cochran-Armitage trend:   Z = sum w_i (k_i - n_i pbar) / sqrt(pbar (1 - pbar) (sum n_i w_i^2
//                             - (sum n_i w_i)^2 / N)), one-sided p = 1 - Phi(Z)
//   bootstrap:                percentile interval of B statistics of resamples (with replacement)
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace podia::analysis {

/// An estimate with its interval; n is the number of runs (or samples) it rests on. A
/// deterministic measurement (one run of a deterministic model) has lo = hi = value.
struct Estimate {
  double value = 0, lo = 0, hi = 0;
  int n = 0;
  bool exact = false;  ///< a deterministic measurement: no sampling interval
};

/// The two-sided normal quantile z with P(|Z| < z) = level (0 < level < 1).
double normal_quantile(double level);
/// Student t quantile for a two-sided interval at `level` with `df` degrees of freedom
/// (df >= 1; a Cornish-Fisher expansion, within 1e-3 of the tables for df >= 3).
double t_quantile(double level, int df);

/// Wilson score interval for k successes in n trials; n = 0 gives value NaN and [0, 1].
Estimate wilson(int k, int n, double level);
/// Newcombe's hybrid score interval for p1 - p2 (k1 of n1 minus k2 of n2).
Estimate newcombe(int k1, int n1, int k2, int n2, double level);

/// Least-squares slope of y on x with its t interval; fewer than 3 points give NaN, [-inf, inf].
Estimate regression_slope(std::span<const double> x, std::span<const double> y, double level);

/// Cochran-Armitage test for a linear trend in k_i / n_i over scores w_i: one-sided p value
/// for a rise (NaN when every run failed or none did).
double trend_p_value(std::span<const double> w, std::span<const int> k, std::span<const int> n);

/// Spearman rank correlation (average ranks for ties); NaN for fewer than 3 pairs.
double spearman(std::span<const double> x, std::span<const double> y);
double mean(std::span<const double> v);
/// Sample standard deviation (n - 1); NaN for fewer than 2 values.
double stddev(std::span<const double> v);

/// SplitMix64: the bootstrap's seeded generator.
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next();
  /// Uniform integer in [0, n).
  std::size_t below(std::size_t n);
};

/// Percentile bootstrap over `groups` independent samples: each replicate resamples every
/// group with replacement (same sizes) and calls `stat` on the resampled groups. The point
/// value is `stat` on the data; replicates giving NaN are dropped (n counts the data's values).
/// Fewer than 2 values in any group gives the point value and an infinite interval.
Estimate bootstrap(const std::vector<std::vector<double>>& groups,
                   const std::function<double(const std::vector<std::vector<double>>&)>& stat, double level,
                   int replicates, std::uint64_t seed);

}  // namespace podia::analysis
