#pragma once
/// The summary figure of one run (run.png): path over the terrain, tilt, foot angles, lengths and
/// active forces, the order parameter, the spectrum of y and a unit-circle snapshot of the angles.
#include <opencv2/core.hpp>

#include "render/run_data.hpp"

namespace podia::render {

cv::Mat run_figure(const RunData& r);

/// |FFT| of y(t) (least-squares line removed, resampled to the median step) over [50, 100], or over the
/// second half of a shorter run. freq[k] = k / (n dt), amp[k] = 2 |Y_k| / n, k = 1 .. n/2.
struct Spectrum {
  std::vector<double> freq, amp;
  double t0 = 0, t1 = 0;
};
Spectrum y_spectrum(const RunData& r);

}  // namespace podia::render
