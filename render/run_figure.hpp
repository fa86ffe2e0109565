#pragma once
/// The summary figure of one run (run.png): path over the terrain, tilt, foot angles, lengths and
/// active forces, the order parameter, the spectrum of y and a unit-circle snapshot of the angles.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/run_data.hpp"

namespace podia::render {

/// The panels, top to bottom, left to right: "snapshots" (the body at six times along the whole
/// path, equal scales), "path" (y stretched), "tilt" (left out for a point mass), "angles",
/// "lengths", "forces" (the last 5 time units as lines for N <= 10, else whole-run foot x time
/// rasters), "pulling" (fraction of feet pulling / pushing), "raster" (push / pull / detached per
/// foot over the whole run), "raster-end" (the same over the last 10 time units; runs longer than 15),
/// "order" (p(t), its running and window means; left out for N <= 2), "spectrum" (normalised to the peak) and
/// "circle" (the angles on the unit circle, feet 1..N).
std::vector<std::string> run_figure_panels(const RunData& r);
/// Whether the tilt beta carries anything (a body with spacing > 0 that tilts at all).
bool tilt_matters(const RunData& r);
/// Drawn in `u` (model units by default; "asterias": mm, s, mN, see Units).
cv::Mat run_figure(const RunData& r, const Units& u = {});

/// A foot's state at sample i: detached (l NaN), else push (F_a > 0) or pull (F_a < 0; at F_a = 0
/// the control law's side).
enum class FootState { push, pull, detached };
FootState foot_state(const RunData& r, int n, std::size_t i);
/// The colours of the states in the raster and the snapshots (BGR).
cv::Scalar foot_state_color(FootState s);

/// |FFT| of y(t) (least-squares line removed, resampled to the median step) over [50, 100], or over the
/// second half of a shorter run. freq[k] = k / (n dt), amp[k] = 2 |Y_k| / n, k = 1 .. n/2.
struct Spectrum {
  std::vector<double> freq, amp;
  double t0 = 0, t1 = 0;
};
Spectrum y_spectrum(const RunData& r);

}  // namespace podia::render
