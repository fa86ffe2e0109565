// Vertical spectrum: one-sided power of the mean-removed y via cv::dft (see spectrum.hpp).
#include "analysis/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

namespace podia::analysis {

Spectrum vertical_spectrum(std::span<const double> y, double dt) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const int n = static_cast<int>(y.size());
  if (n < 4 || !(dt > 0)) return {nan, nan, nan, nan};

  double mean = 0;
  for (double v : y) mean += v;
  mean /= n;
  cv::Mat in(1, n, CV_64F);
  auto* row = in.ptr<double>(0);
  double var = 0;
  for (int i = 0; i < n; ++i) {
    row[i] = y[i] - mean;
    var += row[i] * row[i];
  }
  var /= n;

  // Exact length: cv::dft handles any n (mixed radix), so the bins sit at k / (n dt).
  cv::Mat out;
  cv::dft(in, out, cv::DFT_COMPLEX_OUTPUT);
  const auto* X = out.ptr<cv::Vec2d>(0);
  const int half = n / 2;
  std::vector<double> power(half + 1);  // power[k], k = 0..n/2, one-sided
  const double norm = 1.0 / (static_cast<double>(n) * n);
  double total = 0;  // non-DC
  for (int k = 0; k <= half; ++k) {
    const double c = (k == 0 || (n % 2 == 0 && k == half)) ? 1.0 : 2.0;
    power[k] = c * (X[k][0] * X[k][0] + X[k][1] * X[k][1]) * norm;
    if (k > 0) total += power[k];
  }
  const double y_std = std::sqrt(var);
  if (!(total > 0)) return {nan, nan, y_std, nan};

  int peak = 1;
  for (int k = 2; k <= half; ++k) {
    if (power[k] > power[peak]) peak = k;
  }
  // Neighbours that exist and are not DC (DC holds only rounding once the mean is removed).
  const double left = peak - 1 >= 1 ? power[peak - 1] : 0.0;
  const double right = peak + 1 <= half ? power[peak + 1] : 0.0;
  const double band = left + power[peak] + right;

  // Three-bin refinement (Jacobsen's estimator, see spectrum.hpp): for a rectangular window
  // delta = Re[(X_{k-1} - X_{k+1}) / (2 X_k - X_{k-1} - X_{k+1})].
  double delta = 0;
  if (peak - 1 >= 1 && peak + 1 <= half) {
    const std::complex<double> xl(X[peak - 1][0], X[peak - 1][1]);
    const std::complex<double> xc(X[peak][0], X[peak][1]);
    const std::complex<double> xr(X[peak + 1][0], X[peak + 1][1]);
    const std::complex<double> denom = 2.0 * xc - xl - xr;
    if (std::norm(denom) > 0) delta = std::clamp(std::real((xl - xr) / denom), -1.0, 1.0);
  }
  const double frequency = (peak + delta) / (n * dt);
  return {frequency, band / total, y_std, std::sqrt(2 * band)};
}

}  // namespace podia::analysis
