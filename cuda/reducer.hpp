#pragma once
/// Per-run measures reduced inside the GPU thread (MODEL.md §4), the device twin of
/// analysis::RunAccumulator::sample / event: the same sums in the same order, so the host's
/// finish (cuda/finish.hpp, the rule of RunAccumulator::finish) sees the same numbers.
///
///   whole run      last_t, max |beta|, min clearance, first non-finite sample, first sample
///                  with clearance <= 0, first sample with |beta| > beta_max, steps (detaches)
///   metric window  first / last (t, x, W), sum of y, sum of p(theta) over samples with p != NaN
///   spectrum       y samples go to the instance's column of DeviceJob::spectrum_y
///   strokes        attach -> detach durations with stroke_from <= t_attach, t_detach <= stroke_to
///
/// p(theta) = min(1, 2 / N_c), N_c = 1 + #{sorted gaps > eps}, NaN angles ignored
/// (analysis/order.hpp); the angles are sorted in place by insertion (N is small).
/// Plain C++ with PODIA_HD: the CPU build compiles and tests exactly this code.
#include <cmath>

#include "cuda/job.hpp"
#include "kernels/event_kind.hpp"
#include "kernels/state.hpp"

namespace podia::cuda {

/// A quiet NaN (::nan is a host and a device function; numeric_limits is host-only).
PODIA_HD inline double nan_value() { return ::nan(""); }
PODIA_HD inline bool is_nan(double x) { return x != x; }
PODIA_HD inline bool is_finite(double x) { return (x - x) == 0.0; }

/// Time tolerance on window edges (analysis::RunAccumulator::tol).
inline constexpr double window_tol = 1e-9;

PODIA_HD inline bool inside(double t, double from, double to) {
  return t >= from - window_tol && t <= to + window_tol;
}

/// Order parameter of the n angles th[0..n) (reordered in place); NaN if every angle is NaN.
PODIA_HD inline double order_parameter(Strided<double> th, int n, double eps) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double v = th[i];
    if (!is_nan(v)) th[m++] = v;
  }
  if (m == 0) return nan_value();
  for (int i = 1; i < m; ++i) {  // insertion sort: N is small, and no allocation
    const double v = th[i];
    int j = i - 1;
    while (j >= 0 && th[j] > v) {
      th[j + 1] = th[j];
      --j;
    }
    th[j + 1] = v;
  }
  int clusters = 1;
  for (int i = 1; i < m; ++i)
    if (th[i] - th[i - 1] > eps) ++clusters;  // a gap equal to eps stays in the cluster
  const double p = 2.0 / clusters;
  return p < 1.0 ? p : 1.0;
}

PODIA_HD inline void reset(RunReduction& r) {
  const double nan = nan_value();
  r.last_t = r.max_abs_beta = r.min_clearance = r.nonfinite_time = r.touch_time = r.tilt_time = nan;
  r.m_t0 = r.m_x0 = r.m_W0 = r.m_t1 = r.m_x1 = r.m_W1 = nan;
  r.y_sum = r.p_sum = 0;
  r.spec_t0 = r.spec_t1 = nan;
  r.stroke_sum = 0;
  r.fail = 0;
  r.fail_time = nan;
  r.steps = r.metric_n = r.p_n = r.spec_n = r.strokes = r.traj_n = 0;
}

/// One sample at time t (RunAccumulator::sample). `theta`: the N foot angles, reordered by the
/// order parameter; `spectrum_y`: this instance's column (room for w.spectrum_cap samples).
PODIA_HD inline void sample(RunReduction& r, const ReduceConfig& w, double t, double x, double y, double beta,
                            double W, Strided<double> theta, int feet, double clearance,
                            Strided<double> spectrum_y) {
  r.last_t = t;
  if (!(is_finite(x) && is_finite(y) && is_finite(beta) && is_finite(W) && is_finite(clearance))) {
    if (is_nan(r.nonfinite_time)) r.nonfinite_time = t;
    return;
  }
  // A new running maximum of |beta| above beta_max is the first sample above it.
  const double ab = lane::abs(beta);
  if (is_nan(r.max_abs_beta) || ab > r.max_abs_beta) {
    r.max_abs_beta = ab;
    if (is_nan(r.tilt_time) && ab > w.beta_max) r.tilt_time = t;
  }
  if (is_nan(r.min_clearance) || clearance < r.min_clearance) r.min_clearance = clearance;
  if (clearance <= 0 && is_nan(r.touch_time)) r.touch_time = t;

  if (inside(t, w.metric_from, w.metric_to)) {
    if (r.metric_n == 0) {
      r.m_t0 = t;
      r.m_x0 = x;
      r.m_W0 = W;
    }
    r.m_t1 = t;
    r.m_x1 = x;
    r.m_W1 = W;
    ++r.metric_n;
    r.y_sum += y;
    const double p = order_parameter(theta, feet, w.order_eps);
    if (!is_nan(p)) {
      r.p_sum += p;
      ++r.p_n;
    }
  }
  if (inside(t, w.spectrum_from, w.spectrum_to)) {
    if (r.spec_n == 0) r.spec_t0 = t;
    r.spec_t1 = t;
    if (r.spec_n < w.spectrum_cap) spectrum_y[r.spec_n] = y;
    ++r.spec_n;
  }
}

/// Forwards the kernel's events to the reduction (only attach and detach matter, as in the
/// CPU engine's AccumulatorObserver). `attach_t`: per-foot attach time, NaN before the first.
struct ReduceObserver {
  RunReduction* r;
  Strided<double> attach_t;
  double stroke_from, stroke_to;

  template <class M, class T>
  PODIA_HD void on_event(const M& m, int foot, EventKind kind, const T& t) {
    if (!m) return;
    if (kind == EventKind::attach) {
      attach_t[foot] = t;
    } else if (kind == EventKind::detach) {
      ++r->steps;
      const double a = attach_t[foot];
      if (!is_nan(a) && a >= stroke_from - window_tol && t <= stroke_to + window_tol) {
        r->stroke_sum += t - a;
        ++r->strokes;
      }
      attach_t[foot] = nan_value();
    }
  }
};

}  // namespace podia::cuda
