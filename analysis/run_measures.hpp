#pragma once
// Per-run measures (MODEL.md §4), reduced while the run integrates. With e the direction and
// samples (t_i, x_i, y_i, beta_i, W_i, theta_i) taken every sample_dt, and [t0, t1] the first
// and last sample times inside the metric window [metric_from, metric_to]:
//   x_displacement     = x(t1) - x(t0)
//   mean_speed         = e (x(t1) - x(t0)) / (t1 - t0)
//   mean_height        = mean of y_i over the metric window
//   mean_p             = mean of p(theta_i) over the metric window (samples with p = NaN skipped)
//   mean P_a           = (W(t1) - W(t0)) / (t1 - t0)          (W = integral of P_a)
//   cost_of_locomotion = mean P_a / |x(t1) - x(t0)|             (the paper's definition)
//   cost_of_transport  = (W(t1) - W(t0)) / |x(t1) - x(t0)|      (energy per distance)
//   frequency, peak_share, y_std, band_amplitude: vertical_spectrum of y over the spectrum window
//   mean_stroke        = mean (t_detach - t_attach) over strokes with stroke_from <= t_attach
//                        and t_detach <= stroke_to; a foot's first, partial stroke never counts
//   max_abs_beta, min_clearance, steps (detach events): over the whole run.
// Failure clauses (a)-(d) and the gait rule: see rule.hpp.
#include <limits>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/rule.hpp"
#include "kernels/event_kind.hpp"

namespace podia::analysis {

/// Everything one run reports. A measure that needs a window is NaN when the run failed
/// before that window ended (or never covered it).
struct RunMeasures {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Failure failure = Failure::none;  ///< which clause failed the run, none if stable
  double failure_time = nan;        ///< when it failed (metric_to for a stall), NaN if stable
  Gait gait = Gait::unstable;
  double x_displacement = nan;      ///< x(last) - x(first) over the metric window
  double mean_speed = nan;          ///< along e over the metric window
  double mean_height = nan;         ///< mean y over the metric window
  double max_abs_beta = nan;        ///< max |beta| over the whole run
  double min_clearance = nan;       ///< min body-point height above terrain, whole run
  double mean_p = nan;              ///< time-mean order parameter over the metric window
  double frequency = nan;           ///< dominant frequency of y over the spectrum window
  double peak_share = nan;          ///< spectral power share of the peak (+-1 bin)
  double y_std = nan;               ///< standard deviation of y over the spectrum window
  double band_amplitude = nan;      ///< amplitude of the peak band (a sine's A)
  double cost_of_locomotion = nan;  ///< (mean P_a over metric window) / x-distance in it
  double cost_of_transport = nan;   ///< (W(t1) - W(t0)) / x-distance over the metric window
  double mean_stroke = nan;         ///< mean power-stroke duration in the stroke window
  int steps = 0;                    ///< detach events over the whole run
  int strokes = 0;                  ///< strokes counted in mean_stroke
};

/// All fields by name; failure and gait as their names; NaN becomes null.
nlohmann::json to_json(const RunMeasures& m);
void to_json(nlohmann::json& j, const RunMeasures& m);

/// A run reduced to what its measures need, wherever it was reduced (RunAccumulator here,
/// the CUDA reducer on a device): `finish_run` applies the rule to it. Times are NaN when
/// the thing never happened; the metric and spectrum windows keep their first and last
/// sample inside.
struct RunTotals {
  double last_t, max_abs_beta, min_clearance;
  double nonfinite_time, touch_time, tilt_time;  ///< the samples' own clauses (a), (b), (d)
  int steps;
  int metric_n;
  double m_t0, m_x0, m_W0, m_t1, m_x1, m_W1;
  double y_sum, p_sum;
  int p_n;
  int spec_n;  ///< samples in the spectrum window (spectrum_y holds them, or fewer if capped)
  double spec_t0, spec_t1;
  std::span<const double> spectrum_y;
  int strokes;
  double stroke_sum;
};

/// The run's measures from its totals. `kernel_failure`/`failure_time`: what the integrator
/// saw (none, nonfinite, touch or tilt, and when; a NaN time means "at the last sample"). The
/// samples' clauses are a backstop and the earliest failure wins (the kernel's on a tie); then
/// the stall clause (c) and the gait rule. `direction`: e, +1 or -1.
RunMeasures finish_run(const RunTotals& r, double direction, const Windows& w, const Rule& rule,
                       Failure kernel_failure, double failure_time);

/// Streaming reducer for one run: fed a sample every Windows::sample_dt and every event while
/// the run integrates; stores nothing per sample except y inside the spectrum window and the
/// running-maximum records of |beta| (so the tilt time is known for any beta_max at finish).
class RunAccumulator {
 public:
  /// `feet`: N; `direction`: e, +1 or -1; `windows`: where each measure is taken.
  RunAccumulator(int feet, double direction, const Windows& windows);

  /// One sample at time t (times increasing). `theta`: the N foot angles (rad; NaN for a
  /// detached foot); `W`: active work so far; `clearance`: min over body points of the height
  /// above the terrain. A non-finite x, y, beta, W or clearance marks clause (a) at t and the
  /// sample is otherwise ignored; clearance <= 0 marks clause (b) at t.
  void sample(double t, double x, double y, double beta, double W, std::span<const double> theta,
              double clearance);

  /// An event of `foot` at time t: attach starts a power stroke, detach ends it (and counts a
  /// step); touch marks clause (b); push and pull are ignored.
  void event(double t, int foot, podia::EventKind kind);

  /// The run's measures. `kernel_failure`/`failure_time`: what the integrator saw (none,
  /// nonfinite, touch or tilt, and when; a NaN time means "at the last sample"). The samples'
  /// own clauses (a), (b), (d with rule.beta_max) are checked as a backstop and the earliest
  /// failure wins (the kernel's on a tie). Then the stall clause (c) and the gait rule.
  RunMeasures finish(Failure kernel_failure, double failure_time, const Rule& rule) const;

  /// Forget the run, keeping all allocations, to accumulate the next one.
  void reset();

  int feet() const { return feet_; }
  double direction() const { return e_; }
  const Windows& windows() const { return w_; }

 private:
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  static constexpr double tol = 1e-9;  // time tolerance on window edges

  /// Running statistics of one window: first and last sample inside it.
  struct Span {
    int n = 0;
    double t0 = nan, x0 = nan, W0 = nan;
    double t1 = nan, x1 = nan, W1 = nan;
  };

  bool inside(double t, double from, double to) const {
    return t >= from - tol && t <= to + tol;
  }

  int feet_;
  double e_;
  Windows w_;

  // whole run
  double last_t_ = nan;
  double max_abs_beta_ = nan;
  double min_clearance_ = nan;
  double nonfinite_time_ = nan;  // clause (a) from samples
  double touch_time_ = nan;      // clause (b) from samples or touch events
  std::vector<double> beta_record_t_, beta_record_v_;  // |beta| each time its running max rises
  int steps_ = 0;

  // metric window
  Span metric_;
  double y_sum_ = 0;
  double p_sum_ = 0;
  int p_n_ = 0;

  // spectrum window
  std::vector<double> spectrum_y_;
  double spectrum_t0_ = nan, spectrum_t1_ = nan;

  // power strokes: attach time per foot, NaN until the foot's first attach event
  std::vector<double> attach_t_;
  double stroke_sum_ = 0;
  int strokes_ = 0;

  std::vector<double> scratch_;  // order-parameter sort buffer
};

}  // namespace podia::analysis
