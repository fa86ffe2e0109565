// Streaming per-run measures and the failure / gait verdict (MODEL.md §4; see run_measures.hpp).
#include "analysis/run_measures.hpp"

#include <cassert>
#include <cmath>

#include "analysis/order.hpp"
#include "analysis/spectrum.hpp"

namespace podia::analysis {

RunAccumulator::RunAccumulator(int feet, double direction, const Windows& windows)
    : feet_(feet), e_(direction), w_(windows) {
  assert(feet >= 1);
  assert(direction == 1.0 || direction == -1.0);
  const auto spectrum_samples =
      static_cast<std::size_t>((w_.spectrum_to - w_.spectrum_from) / w_.sample_dt + 2);
  spectrum_y_.reserve(spectrum_samples);
  attach_t_.reserve(static_cast<std::size_t>(feet));
  scratch_.reserve(static_cast<std::size_t>(feet));
  beta_record_t_.reserve(64);
  beta_record_v_.reserve(64);
  reset();
}

void RunAccumulator::reset() {
  last_t_ = nan;
  max_abs_beta_ = nan;
  min_clearance_ = nan;
  nonfinite_time_ = nan;
  touch_time_ = nan;
  beta_record_t_.clear();
  beta_record_v_.clear();
  steps_ = 0;
  metric_ = Span{};
  y_sum_ = 0;
  p_sum_ = 0;
  p_n_ = 0;
  spectrum_y_.clear();
  spectrum_t0_ = spectrum_t1_ = nan;
  attach_t_.assign(static_cast<std::size_t>(feet_), nan);
  stroke_sum_ = 0;
  strokes_ = 0;
}

void RunAccumulator::sample(double t, double x, double y, double beta, double W,
                            std::span<const double> theta, double clearance) {
  assert(static_cast<int>(theta.size()) == feet_);
  last_t_ = t;
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(beta) && std::isfinite(W) &&
        std::isfinite(clearance))) {
    if (std::isnan(nonfinite_time_)) nonfinite_time_ = t;
    return;
  }

  // Whole run. A new running maximum of |beta| is recorded with its time, so finish() can
  // find the first sample above any beta_max.
  const double ab = std::fabs(beta);
  if (std::isnan(max_abs_beta_) || ab > max_abs_beta_) {
    max_abs_beta_ = ab;
    beta_record_t_.push_back(t);
    beta_record_v_.push_back(ab);
  }
  if (std::isnan(min_clearance_) || clearance < min_clearance_) min_clearance_ = clearance;
  if (clearance <= 0 && std::isnan(touch_time_)) touch_time_ = t;

  if (inside(t, w_.metric_from, w_.metric_to)) {
    if (metric_.n == 0) {
      metric_.t0 = t;
      metric_.x0 = x;
      metric_.W0 = W;
    }
    metric_.t1 = t;
    metric_.x1 = x;
    metric_.W1 = W;
    ++metric_.n;
    y_sum_ += y;
    const double p = order_parameter(theta, scratch_, w_.order_eps);
    if (!std::isnan(p)) {
      p_sum_ += p;
      ++p_n_;
    }
  }
  if (inside(t, w_.spectrum_from, w_.spectrum_to)) {
    if (spectrum_y_.empty()) spectrum_t0_ = t;
    spectrum_t1_ = t;
    spectrum_y_.push_back(y);
  }
}

void RunAccumulator::event(double t, int foot, podia::EventKind kind) {
  assert(foot >= 0 && foot < feet_);
  auto& attach = attach_t_[static_cast<std::size_t>(foot)];
  switch (kind) {
    case podia::EventKind::attach:
      attach = t;
      break;
    case podia::EventKind::detach:
      ++steps_;
      // attach is NaN for the first, partial stroke of a foot attached at t = 0.
      if (!std::isnan(attach) && attach >= w_.stroke_from - tol && t <= w_.stroke_to + tol) {
        stroke_sum_ += t - attach;
        ++strokes_;
      }
      attach = nan;
      break;
    case podia::EventKind::touch:
      if (std::isnan(touch_time_)) touch_time_ = t;
      break;
    case podia::EventKind::push:
    case podia::EventKind::pull:
      break;
  }
}

RunMeasures RunAccumulator::finish(Failure kernel_failure, double failure_time, const Rule& rule) const {
  double tilt_time = nan;
  for (std::size_t i = 0; i < beta_record_v_.size(); ++i) {
    if (beta_record_v_[i] > rule.beta_max) {  // first sample with |beta| > beta_max
      tilt_time = beta_record_t_[i];
      break;
    }
  }
  const RunTotals r{.last_t = last_t_,
                    .max_abs_beta = max_abs_beta_,
                    .min_clearance = min_clearance_,
                    .nonfinite_time = nonfinite_time_,
                    .touch_time = touch_time_,
                    .tilt_time = tilt_time,
                    .steps = steps_,
                    .metric_n = metric_.n,
                    .m_t0 = metric_.t0,
                    .m_x0 = metric_.x0,
                    .m_W0 = metric_.W0,
                    .m_t1 = metric_.t1,
                    .m_x1 = metric_.x1,
                    .m_W1 = metric_.W1,
                    .y_sum = y_sum_,
                    .p_sum = p_sum_,
                    .p_n = p_n_,
                    .spec_n = static_cast<int>(spectrum_y_.size()),
                    .spec_t0 = spectrum_t0_,
                    .spec_t1 = spectrum_t1_,
                    .spectrum_y = spectrum_y_,
                    .strokes = strokes_,
                    .stroke_sum = stroke_sum_};
  return finish_run(r, e_, w_, rule, kernel_failure, failure_time);
}

RunMeasures finish_run(const RunTotals& r, double direction, const Windows& w, const Rule& rule,
                       Failure kernel_failure, double failure_time) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double tol = 1e-9;  // time tolerance on window edges
  RunMeasures m;
  m.max_abs_beta = r.max_abs_beta;
  m.min_clearance = r.min_clearance;
  m.steps = r.steps;

  // Earliest failure: the kernel's first, so it wins ties; then the samples' backstops.
  if (kernel_failure != Failure::none) {
    m.failure = kernel_failure;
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

  // A window's measures stand only if the run had not failed before the window ended, and
  // its samples cover [from, to] to within one sample interval at each end.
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
    // Reading of MODEL.md §4: "x-distance travelled" is |x(t1) - x(t0)|, and the mean of
    // P_a over the window is (W(t1) - W(t0)) / (t1 - t0) since W integrates P_a.
    m.cost_of_locomotion = (dW / dt) / std::fabs(dx);
    m.cost_of_transport = dW / std::fabs(dx);
  }

  if (survived(w.spectrum_to) && covered(r.spec_n, r.spec_t0, r.spec_t1, w.spectrum_from, w.spectrum_to)) {
    const Spectrum s = vertical_spectrum(r.spectrum_y, w.sample_dt);
    m.frequency = s.frequency;
    m.peak_share = s.peak_share;
    m.y_std = s.y_std;
    m.band_amplitude = s.band_amplitude;
  }

  // Strokes are complete inside their window; the samples must still reach its end.
  m.strokes = r.strokes;
  if (survived(w.stroke_to) && !std::isnan(r.last_t) && r.last_t >= w.stroke_to - w.sample_dt - tol &&
      r.strokes > 0) {
    m.mean_stroke = r.stroke_sum / r.strokes;
  }

  // Clause (c), the stall, only for a run that is otherwise stable; NaN speed (a window the
  // samples never covered) cannot be judged and leaves the run unstable without a clause.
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

nlohmann::json to_json(const RunMeasures& m) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"failure", to_string(m.failure)},
          {"failure_time", num(m.failure_time)},
          {"gait", to_string(m.gait)},
          {"x_displacement", num(m.x_displacement)},
          {"mean_speed", num(m.mean_speed)},
          {"mean_height", num(m.mean_height)},
          {"max_abs_beta", num(m.max_abs_beta)},
          {"min_clearance", num(m.min_clearance)},
          {"mean_p", num(m.mean_p)},
          {"frequency", num(m.frequency)},
          {"peak_share", num(m.peak_share)},
          {"y_std", num(m.y_std)},
          {"band_amplitude", num(m.band_amplitude)},
          {"cost_of_locomotion", num(m.cost_of_locomotion)},
          {"cost_of_transport", num(m.cost_of_transport)},
          {"mean_stroke", num(m.mean_stroke)},
          {"steps", m.steps},
          {"strokes", m.strokes}};
}

void to_json(nlohmann::json& j, const RunMeasures& m) { j = to_json(m); }

}  // namespace podia::analysis
