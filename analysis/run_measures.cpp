// Streaming per-run measures and the failure / gait verdict (docs/model.md §4; see run_measures.hpp).
#include "analysis/run_measures.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "analysis/order.hpp"
#include "analysis/spectrum.hpp"

namespace podia::analysis {

ReduceConfig reduce_config(const Windows& w, const Rule& rule) {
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

RunAccumulator::RunAccumulator(int feet, double direction, const Windows& windows, double beta_max)
    : feet_(feet), e_(direction), w_(windows) {
  assert(feet >= 1);
  assert(direction == 1.0 || direction == -1.0);
  Rule rule;
  rule.beta_max = beta_max;
  rc_ = reduce_config(w_, rule);
  spectrum_y_.assign(std::size_t(rc_.spectrum_cap), 0.0);
  attach_t_.resize(std::size_t(feet));
  scratch_.resize(std::size_t(feet));
  reset();
}

void RunAccumulator::reset() {
  analysis::reset(r_);
  std::fill(attach_t_.begin(), attach_t_.end(), nan_value());
}

void RunAccumulator::sample(double t, double x, double y, double beta, double W,
                            std::span<const double> theta, double clearance, double push_power,
                            double pull_power, double pulling) {
  assert(static_cast<int>(theta.size()) == feet_);
  // Samples closer than sample_dt (a caller's own clock) may outgrow the room: make more.
  if (r_.spec_n >= rc_.spectrum_cap && inside(t, rc_.spectrum_from, rc_.spectrum_to)) {
    rc_.spectrum_cap *= 2;
    spectrum_y_.resize(std::size_t(rc_.spectrum_cap));
  }
  reduce_sample(r_, rc_, t, x, y, beta, W, {theta.data(), 1}, {scratch_.data(), 1}, feet_, clearance,
                {spectrum_y_.data(), 1}, push_power, pull_power, pulling);
}

void RunAccumulator::event(double t, int foot, podia::EventKind kind) {
  assert((foot >= 0 && foot < feet_) || kind == podia::EventKind::capped);
  reduce_event(r_, rc_, {attach_t_.data(), 1}, t, foot, kind);
}

RunMeasures RunAccumulator::finish(Failure kernel_failure, double failure_time, const Rule& rule) const {
  assert(rule.beta_max == rc_.beta_max && "the tilt backstop was reduced for the constructor's beta_max");
  const std::size_t stored = std::size_t(std::min(r_.spec_n, rc_.spectrum_cap));
  return finish_run(r_, std::span<const double>(spectrum_y_.data(), stored), e_, w_, rule, kernel_failure,
                    failure_time);
}

RunMeasures finish_run(const RunTotals& r, std::span<const double> spectrum_y, double direction,
                       const Windows& w, const Rule& rule, Failure kernel_failure, double failure_time) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double tol = 1e-9;  // time tolerance on window edges
  RunMeasures m;
  m.max_abs_beta = r.max_abs_beta;
  m.min_clearance = r.min_clearance;
  m.steps = r.steps;
  m.adhesion_detachments = r.adhesion_detachments;
  m.friction_detachments = r.friction_detachments;
  m.capped_steps = r.capped_steps;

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
    // Reading of docs/model.md §4: "x-distance travelled" is |x(t1) - x(t0)|, and the mean of
    // P_a over the window is (W(t1) - W(t0)) / (t1 - t0) since W integrates P_a.
    m.cost_of_locomotion = (dW / dt) / std::fabs(dx);
    m.cost_of_transport = dW / std::fabs(dx);
    m.push_work = r.push_work;
    m.pull_work = r.pull_work;
    m.pull_fraction = r.pull_sum / r.metric_n;
  }

  if (survived(w.spectrum_to) && covered(r.spec_n, r.spec_t0, r.spec_t1, w.spectrum_from, w.spectrum_to)) {
    const Spectrum s = vertical_spectrum(spectrum_y, w.sample_dt);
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
    m.x_total = r.last_x - r.first_x;
  }
  return m;
}

namespace {
nlohmann::json json_value(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json json_value(int v) { return v; }
nlohmann::json json_value(Failure f) { return to_string(f); }
nlohmann::json json_value(Gait g) { return to_string(g); }
}  // namespace

nlohmann::json to_json(const RunMeasures& m) {
  nlohmann::json j = nlohmann::json::object();
#define PODIA_X(type, name, init, meaning) j[#name] = json_value(m.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return j;
}

void to_json(nlohmann::json& j, const RunMeasures& m) { j = to_json(m); }

}  // namespace podia::analysis
