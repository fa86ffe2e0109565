#include "analysis/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace podia::analysis {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Inverse of the standard normal CDF (Acklam's rational approximation, |error| < 1.2e-9).
double inverse_normal_cdf(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - lo) return -inverse_normal_cdf(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

std::vector<double> ranks(std::span<const double> v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * double(i + j) + 1;
    i = j + 1;
  }
  return r;
}

double pearson(std::span<const double> x, std::span<const double> y) {
  const double mx = mean(x), my = mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : kNan;
}

}  // namespace

double normal_quantile(double level) { return -inverse_normal_cdf((1 - level) / 2); }

double t_quantile(double level, int df) {
  if (df <= 0) return kInf;
  // Newton on the two-sided mass 2 int_0^t f(s) ds (Simpson, 512 panels), from the normal z
  const double nu = df;
  const double c = std::exp(std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2)) / std::sqrt(nu * M_PI);
  auto f = [&](double s) { return c * std::pow(1 + s * s / nu, -(nu + 1) / 2); };
  auto mass = [&](double t) {
    const int m = 512;
    const double h = t / m;
    double sum = f(0) + f(t);
    for (int i = 1; i < m; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
    return 2 * sum * h / 3;
  };
  double t = normal_quantile(level);
  for (int it = 0; it < 100; ++it) {
    const double step = (mass(t) - level) / (2 * f(t));
    t = std::max(t / 2, t - step);
    if (std::abs(step) < 1e-10 * t) break;
  }
  return t;
}

Estimate wilson(int k, int n, double level) {
  if (n <= 0) return {kNan, 0, 1, 0, false};
  const double z = normal_quantile(level), p = double(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4 * n)) / (1 + z2n);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half), n, false};
}

Estimate newcombe(int k1, int n1, int k2, int n2, double level) {
  const Estimate a = wilson(k1, n1, level), b = wilson(k2, n2, level);
  if (n1 <= 0 || n2 <= 0) return {kNan, -1, 1, n1 + n2, false};
  const double d = a.value - b.value;
  return {d, d - std::hypot(a.value - a.lo, b.hi - b.value), d + std::hypot(a.hi - a.value, b.value - b.lo),
          n1 + n2, false};
}

Estimate regression_slope(std::span<const double> x, std::span<const double> y, double level) {
  const int n = int(x.size());
  if (n < 3) return {kNan, -kInf, kInf, n, false};
  const double mx = mean(x), my = mean(y);
  double sxy = 0, sxx = 0;
  for (int i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  if (!(sxx > 0)) return {kNan, -kInf, kInf, n, false};
  const double b = sxy / sxx, a = my - b * mx;
  double ss = 0;
  for (int i = 0; i < n; ++i) ss += (y[i] - a - b * x[i]) * (y[i] - a - b * x[i]);
  const double se = std::sqrt(ss / (n - 2) / sxx), t = t_quantile(level, n - 2);
  return {b, b - t * se, b + t * se, n, false};
}

double trend_p_value(std::span<const double> w, std::span<const int> k, std::span<const int> n) {
  double N = 0, K = 0, sw = 0, sw2 = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    N += n[i];
    K += k[i];
    sw += n[i] * w[i];
    sw2 += n[i] * w[i] * w[i];
  }
  const double pbar = K / N;
  const double var = pbar * (1 - pbar) * (sw2 - sw * sw / N);
  if (!(var > 0)) return kNan;
  double t = 0;
  for (std::size_t i = 0; i < w.size(); ++i) t += w[i] * (k[i] - n[i] * pbar);
  return 0.5 * std::erfc(t / std::sqrt(var) / std::sqrt(2.0));
}

double spearman(std::span<const double> x, std::span<const double> y) {
  if (x.size() < 3) return kNan;
  const auto rx = ranks(x), ry = ranks(y);
  return pearson(rx, ry);
}

double mean(std::span<const double> v) {
  return v.empty() ? kNan : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

double stddev(std::span<const double> v) {
  if (v.size() < 2) return kNan;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::size_t SplitMix64::below(std::size_t n) { return std::size_t(next() % n); }

Estimate bootstrap(const std::vector<std::vector<double>>& groups,
                   const std::function<double(const std::vector<std::vector<double>>&)>& stat, double level,
                   int replicates, std::uint64_t seed) {
  Estimate e;
  e.value = stat(groups);
  for (const auto& g : groups) e.n += int(g.size());
  for (const auto& g : groups)
    if (g.size() < 2) {
      e.lo = -kInf;
      e.hi = kInf;
      return e;
    }
  SplitMix64 rng{seed};
  std::vector<std::vector<double>> re(groups.size());
  std::vector<double> reps;
  reps.reserve(std::size_t(replicates));
  for (int b = 0; b < replicates; ++b) {
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      const auto& g = groups[gi];
      re[gi].resize(g.size());
      for (auto& v : re[gi]) v = g[rng.below(g.size())];
    }
    const double s = stat(re);
    if (std::isfinite(s)) reps.push_back(s);
  }
  if (reps.size() < 10) {
    e.lo = -kInf;
    e.hi = kInf;
    return e;
  }
  std::sort(reps.begin(), reps.end());
  const double tail = (1 - level) / 2;
  auto at = [&](double q) {
    const double pos = q * double(reps.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < reps.size() ? reps[i] * (1 - f) + reps[i + 1] * f : reps[i];
  };
  e.lo = at(tail);
  e.hi = at(1 - tail);
  return e;
}

}  // namespace podia::analysis
