#pragma once
/// The per-run reducer (docs/model.md §4), one code for every backend: the CPU engine's
/// RunAccumulator owns its storage on the host, a CUDA thread runs it on the device. It keeps
///   whole run      last_t, max |beta|, min clearance, first non-finite sample, first sample
///                  with clearance <= 0, first sample with |beta| > beta_max, steps (detaches)
///   metric window  first / last (t, x, W), sum of y, sum of p(theta) over samples with p != NaN,
///                  the push and pull work (trapezoid rule over the sampled push and pull power)
///                  and the sum of the share of feet pulling
///   spectrum       the y samples, in storage the caller owns (room for spectrum_cap of them)
///   strokes        attach -> detach durations with stroke_from <= t_attach, t_detach <= stroke_to
/// and analysis::finish_run (run_measures.hpp) turns the totals into the run's measures.
/// Plain C++ with PODIA_HD: no allocation, no library call the device lacks.
#include <cmath>

#include "analysis/order.hpp"
#include "kernels/event_kind.hpp"
#include "kernels/state.hpp"

namespace podia::analysis {

/// A quiet NaN (::nan is a host and a device function; numeric_limits is host-only).
PODIA_HD inline double nan_value() { return ::nan(""); }
PODIA_HD inline bool is_nan(double x) { return x != x; }
PODIA_HD inline bool is_finite(double x) { return (x - x) == 0.0; }

/// Time tolerance on window edges.
inline constexpr double window_tol = 1e-9;

/// Whether sample time t lies in [from, to] (to within window_tol).
PODIA_HD inline bool inside(double t, double from, double to) {
  return t >= from - window_tol && t <= to + window_tol;
}

/// Windows and thresholds the reducer needs (Windows and Rule flattened: they reach the device).
struct ReduceConfig {
  double metric_from = 80, metric_to = 100;
  double spectrum_from = 50, spectrum_to = 100;
  double stroke_from = 50, stroke_to = 100;
  double order_eps = 0.0628318530717958648;
  double beta_max = 0.5;  ///< rule.beta_max (the sample backstop of clause d)
  int spectrum_cap = 0;   ///< room for y samples of the spectrum window
};

/// The fields of RunTotals, each once: X(type, name, value at the start of a run, meaning).
/// Times are NaN while the thing has not happened; sums start at 0.
#define PODIA_RUN_TOTALS(X)                                                                   \
  X(double, last_t, nan_value(), "time of the last sample")                                   \
  X(double, max_abs_beta, nan_value(), "max |beta| over the finite samples")                  \
  X(double, min_clearance, nan_value(), "min clearance over the finite samples")              \
  X(double, nonfinite_time, nan_value(), "first sample with a non-finite value: clause (a)")  \
  X(double, touch_time, nan_value(), "first sample with clearance <= 0, or touch event: (b)") \
  X(double, tilt_time, nan_value(), "first sample with |beta| > beta_max: clause (d)")        \
  X(double, m_t0, nan_value(), "first sample inside the metric window: t")                    \
  X(double, m_x0, nan_value(), "... its x")                                                   \
  X(double, m_W0, nan_value(), "... its W")                                                   \
  X(double, m_t1, nan_value(), "last sample inside the metric window: t")                     \
  X(double, m_x1, nan_value(), "... its x")                                                   \
  X(double, m_W1, nan_value(), "... its W")                                                   \
  X(double, y_sum, 0.0, "sum of y over the metric window")                                    \
  X(double, p_sum, 0.0, "sum of p(theta) over the metric window's samples with p != NaN")     \
  X(double, spec_t0, nan_value(), "first sample time inside the spectrum window")             \
  X(double, spec_t1, nan_value(), "last sample time inside the spectrum window")              \
  X(double, stroke_sum, 0.0, "sum of the counted strokes' durations")                         \
  X(double, push_work, 0.0, "metric window: trapezoid integral of the sampled push power")    \
  X(double, pull_work, 0.0, "metric window: trapezoid integral of the sampled pull power")    \
  X(double, pull_sum, 0.0, "sum of the share of feet attached and pulling over the window")   \
  X(double, push_power, nan_value(), "push power at the last metric-window sample")           \
  X(double, pull_power, nan_value(), "pull power at the last metric-window sample")           \
  X(int, steps, 0, "detach events")                                                           \
  X(int, metric_n, 0, "samples inside the metric window")                                     \
  X(int, p_n, 0, "of those, samples with p != NaN")                                           \
  X(int, spec_n, 0, "samples inside the spectrum window (stored: at most spectrum_cap)")      \
  X(int, strokes, 0, "strokes counted in stroke_sum")                                         \
  X(int, adhesion_detachments, 0, "let-go events by the adhesion limit")                      \
  X(int, friction_detachments, 0, "let-go events by the friction limit")                      \
  X(int, capped_steps, 0, "steps whose events outran max_events (applied at the step's end)") \
  X(double, first_x, nan_value(), "x at the first finite sample (t = 0)")                     \
  X(double, last_x, nan_value(), "x at the last finite sample")

/// What the reducer keeps of one run (fields: PODIA_RUN_TOTALS). Trivially copyable: a
/// device's totals come back as they are.
struct RunTotals {
#define PODIA_X(type, name, init, meaning) type name;
  PODIA_RUN_TOTALS(PODIA_X)
#undef PODIA_X
};

/// The totals of a run that has not started.
PODIA_HD inline void reset(RunTotals& r) {
#define PODIA_X(type, name, init, meaning) r.name = init;
  PODIA_RUN_TOTALS(PODIA_X)
#undef PODIA_X
}

/// One sample at time t (times increasing). `theta`: the N foot angles (NaN for a detached
/// foot); `sort`: room for N angles, where the order parameter sorts (it may be theta itself);
/// `spectrum_y`: room for w.spectrum_cap y samples. A non-finite x, y, beta, W or clearance
/// marks clause (a) at t and the sample is otherwise ignored; clearance <= 0 marks clause (b).
/// `push_power`, `pull_power`: the active power sum_n F_a,n dl_n/dt of the pushing and the
/// pulling feet at t; `pulling`: the share of the N feet attached and pulling (all three read
/// inside the metric window only; the sampler computes them there).
PODIA_HD inline void reduce_sample(RunTotals& r, const ReduceConfig& w, double t, double x, double y,
                                   double beta, double W, Strided<const double> theta, Strided<double> sort,
                                   int feet, double clearance, Strided<double> spectrum_y,
                                   double push_power = 0.0, double pull_power = 0.0, double pulling = 0.0) {
  r.last_t = t;
  if (!(is_finite(x) && is_finite(y) && is_finite(beta) && is_finite(W) && is_finite(clearance))) {
    if (is_nan(r.nonfinite_time)) r.nonfinite_time = t;
    return;
  }
  // The first sample above beta_max is the first new running maximum of |beta| above it.
  const double ab = ::fabs(beta);
  if (is_nan(r.max_abs_beta) || ab > r.max_abs_beta) {
    r.max_abs_beta = ab;
    if (is_nan(r.tilt_time) && ab > w.beta_max) r.tilt_time = t;
  }
  if (is_nan(r.min_clearance) || clearance < r.min_clearance) r.min_clearance = clearance;
  if (is_nan(r.first_x)) r.first_x = x;
  r.last_x = x;
  if (clearance <= 0 && is_nan(r.touch_time)) r.touch_time = t;

  if (inside(t, w.metric_from, w.metric_to)) {
    if (r.metric_n == 0) {
      r.m_t0 = t;
      r.m_x0 = x;
      r.m_W0 = W;
    } else {  // trapezoid rule from the previous sample of the window
      r.push_work += 0.5 * (r.push_power + push_power) * (t - r.m_t1);
      r.pull_work += 0.5 * (r.pull_power + pull_power) * (t - r.m_t1);
    }
    r.push_power = push_power;
    r.pull_power = pull_power;
    r.pull_sum += pulling;
    r.m_t1 = t;
    r.m_x1 = x;
    r.m_W1 = W;
    ++r.metric_n;
    r.y_sum += y;
    const double p = order_parameter(theta, feet, sort, w.order_eps);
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

/// An event of `foot` at time t: attach starts a power stroke, detach ends it (and counts a
/// step); a let-go by adhesion or friction is counted and ends the stroke uncounted; touch marks
/// clause (b); push and pull are ignored. `attach_t`: per-foot attach
/// time, NaN before the foot's first attach (a foot attached at t = 0 has no whole stroke).
PODIA_HD inline void reduce_event(RunTotals& r, const ReduceConfig& w, Strided<double> attach_t, double t,
                                  int foot, EventKind kind) {
  switch (kind) {
    case EventKind::attach:
      attach_t[foot] = t;
      break;
    case EventKind::detach: {
      ++r.steps;
      const double a = attach_t[foot];
      if (!is_nan(a) && a >= w.stroke_from - window_tol && t <= w.stroke_to + window_tol) {
        r.stroke_sum += t - a;
        ++r.strokes;
      }
      attach_t[foot] = nan_value();
      break;
    }
    case EventKind::touch:
      if (is_nan(r.touch_time)) r.touch_time = t;
      break;
    case EventKind::adhesion:
    case EventKind::friction:  // the foot let go: its stroke ends, uncounted (it is no step)
      if (kind == EventKind::adhesion)
        ++r.adhesion_detachments;
      else
        ++r.friction_detachments;
      attach_t[foot] = nan_value();
      break;
    case EventKind::capped:  // foot = -1: the lane's step, not a foot
      ++r.capped_steps;
      break;
    case EventKind::push:
    case EventKind::pull:
    case EventKind::kink:
      break;
  }
}

}  // namespace podia::analysis
