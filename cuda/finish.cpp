// RunAccumulator::finish, applied to a RunReduction (see finish.hpp and analysis/run_measures.cpp).
#include "cuda/finish.hpp"

#include <cmath>
#include <limits>

#include "analysis/spectrum.hpp"
#include "cuda/reducer.hpp"

namespace podia::cuda {

ReduceConfig reduce_config(const analysis::Windows& w, const analysis::Rule& rule) {
  ReduceConfig c;
  c.metric_from = w.metric_from;
  c.metric_to = w.metric_to;
  c.spectrum_from = w.spectrum_from;
  c.spectrum_to = w.spectrum_to;
  c.stroke_from = w.stroke_from;
  c.stroke_to = w.stroke_to;
  c.order_eps = w.order_eps;
  c.beta_max = rule.beta_max;
  // At most floor((to - from + 2 tol) / sample_dt) + 1 samples fall inside the window.
  c.spectrum_cap = int((w.spectrum_to - w.spectrum_from) / w.sample_dt + 3);
  return c;
}


analysis::RunMeasures finish(const RunReduction& r, std::span<const double> spectrum_y, double direction,
                             const analysis::Windows& w, const analysis::Rule& rule) {
  using analysis::Failure;
  using analysis::Gait;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double tol = window_tol;
  const Failure kf = kernel_failure(r.fail);
  const double failure_time = kf == Failure::none ? nan : r.fail_time;

  analysis::RunMeasures m;
  m.max_abs_beta = r.max_abs_beta;
  m.min_clearance = r.min_clearance;
  m.steps = r.steps;
  if (kf != Failure::none) {
    m.failure = kf;
    m.failure_time = std::isnan(failure_time) ? r.last_t : failure_time;
  }
  auto consider = [&m](Failure f, double t) {
    if (std::isnan(t)) return;
    if (m.failure == Failure::none || t < m.failure_time) {
      m.failure = f;
      m.failure_time = t;
    }
  };
  consider(Failure::nonfinite, r.nonfinite_time);
  consider(Failure::touch, r.touch_time);
  consider(Failure::tilt, r.tilt_time);

  auto survived = [&](double to) { return m.failure == Failure::none || m.failure_time >= to - tol; };
  auto covered = [&](int n, double t0, double t1, double from, double to) {
    const double slack = w.sample_dt + tol;
    return n >= 2 && t0 <= from + slack && t1 >= to - slack;
  };

  if (survived(w.metric_to) && covered(r.metric_n, r.m_t0, r.m_t1, w.metric_from, w.metric_to)) {
    const double dt = r.m_t1 - r.m_t0;
    const double dx = r.m_x1 - r.m_x0;
    const double dW = r.m_W1 - r.m_W0;
    m.x_displacement = dx;
    m.mean_speed = direction * dx / dt;
    m.mean_height = r.y_sum / r.metric_n;
    m.mean_p = r.p_n > 0 ? r.p_sum / r.p_n : nan;
    m.cost_of_locomotion = (dW / dt) / std::fabs(dx);
    m.cost_of_transport = dW / std::fabs(dx);
  }

  if (survived(w.spectrum_to) && covered(r.spec_n, r.spec_t0, r.spec_t1, w.spectrum_from, w.spectrum_to)) {
    const analysis::Spectrum s = analysis::vertical_spectrum(spectrum_y, w.sample_dt);
    m.frequency = s.frequency;
    m.peak_share = s.peak_share;
    m.y_std = s.y_std;
    m.band_amplitude = s.band_amplitude;
  }

  m.strokes = r.strokes;
  if (survived(w.stroke_to) && !std::isnan(r.last_t) && r.last_t >= w.stroke_to - w.sample_dt - tol &&
      r.strokes > 0) {
    m.mean_stroke = r.stroke_sum / r.strokes;
  }

  if (m.failure == Failure::none && m.mean_speed < rule.stall_speed) {
    m.failure = Failure::stall;
    m.failure_time = w.metric_to;
  }
  if (m.failure != Failure::none || std::isnan(m.mean_speed)) {
    m.gait = Gait::unstable;
  } else {
    m.gait = m.mean_p >= rule.bounce_p ? Gait::bounce : Gait::crawl;
  }
  return m;
}

}  // namespace podia::cuda
