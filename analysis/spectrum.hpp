#pragma once
// Vertical spectrum (docs/model.md §4): FFT of y(t) over the spectrum window, mean removed.
//   y~_i = y_i - mean(y),  X_k = sum_i y~_i exp(-2 pi i k i / n),  f_k = k / (n dt)
//   one-sided power P_k = c_k |X_k|^2 / n^2, c_k = 2 except k = 0 and k = n/2 (c = 1),
//   so that sum_k P_k = var(y) (Parseval).
//   dominant frequency: peak k* = argmax_{k>=1} P_k, refined over the three bins around it
//   with Jacobsen's estimator on the complex bins (exact for a rectangular window's main lobe
//   up to the negative-frequency image):
//     delta = Re[(X_{k*-1} - X_{k*+1}) / (2 X_{k*} - X_{k*-1} - X_{k*+1})],  f = (k* + delta) / (n dt)
//   [reading] a parabola through ln P at the three bins, the usual refinement, is biased by
//   up to 0.18 bin for a rectangular window (1.2% at 15 bins, the paper's crawl frequencies);
//   Jacobsen's stays below 0.01 bin from 3 bins up. No window function is applied, so power
//   shares and amplitudes keep Parseval's normalisation.
//   peak_share     = (P_{k*-1} + P_{k*} + P_{k*+1}) / sum_{k>=1} P_k
//   band_amplitude = sqrt(2 (P_{k*-1} + P_{k*} + P_{k*+1}))   (a sine of amplitude A gives ~A)
//   y_std          = sqrt(var(y)), population variance (1/n), the same one Parseval gives.
#include <span>

namespace podia::analysis {

/// What the vertical spectrum reports; every field NaN when it cannot be computed.
struct Spectrum {
  double frequency;       ///< dominant non-DC frequency (1 / time unit), three-bin refined
  double peak_share;      ///< share of non-DC power in the peak bin and its two neighbours
  double y_std;           ///< standard deviation of y (population, 1/n)
  double band_amplitude;  ///< sqrt(2 * power in peak +-1 bins): ~A for a sine of amplitude A
};

/// Spectrum of `y`, sampled every `dt`, at its exact length (no zero padding, no window
/// function: a rectangular window, so a sine half-way between two bins keeps about 85% of its
/// power in the three peak bins and 100% when it lies on a bin).
/// Fewer than 4 samples gives all NaN; a constant y gives y_std = 0 and the rest NaN.
Spectrum vertical_spectrum(std::span<const double> y, double dt);

}  // namespace podia::analysis
