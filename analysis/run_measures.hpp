#pragma once
// Per-run measures (docs/model.md §4), reduced while the run integrates. With e the direction and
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
//   push_work, pull_work = trapezoid integrals over the metric window of the sampled active
//                        power of the pushing and of the pulling feet (their sum approximates
//                        W(t1) - W(t0) to the sampling error: the power jumps at events)
//   pull_fraction      = mean over the metric window of (feet attached and pulling) / N
//   adhesion_detachments, friction_detachments: let-go events by each limit, whole run
//   x_total            = x(last sample) - x(first sample) of a stable run (NaN if it failed,
//                        a stall included): the displacement over the whole run
//   capped_steps       = steps that used their max_events located rounds with events still
//                        pending: those were applied at the step's end (first order). Many
//                        feet: dt too long for the events (lower it or raise max_events); or a
//                        foot sliding on its push/pull switch, which reaches any cap
// Failure clauses (a)-(d) and the gait rule: see rule.hpp.
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "analysis/rule.hpp"
#include "analysis/run_totals.hpp"
#include "kernels/event_kind.hpp"

namespace podia::analysis {

/// The fields of RunMeasures, each once: X(type, name, initial value, meaning). This list
/// drives the struct, its JSON, the results.csv columns and their parsing
/// (io/results_io.cpp) and the MPI wire format (ensemble/distributed.cpp): adding a
/// measure is one line here (and computing it in finish_run). Types are double, int, Failure
/// or Gait (spelled in full, so the list expands in any namespace); a window's measure starts
/// NaN (see RunMeasures).
#define PODIA_RUN_MEASURES(X)                                                                          \
  X(::podia::analysis::Failure, failure, Failure::none, "which clause failed the run, none if stable") \
  X(double, failure_time, nan, "when it failed (metric_to for a stall), NaN if stable")                \
  X(::podia::analysis::Gait, gait, Gait::unstable, "crawl, bounce or unstable (rule.hpp)")             \
  X(double, x_displacement, nan, "x(last) - x(first) over the metric window")                          \
  X(double, mean_speed, nan, "along e over the metric window")                                         \
  X(double, mean_height, nan, "mean y over the metric window")                                         \
  X(double, max_abs_beta, nan, "max |beta| over the whole run")                                        \
  X(double, min_clearance, nan, "min body-point height above terrain, whole run")                      \
  X(double, mean_p, nan, "time-mean order parameter over the metric window")                           \
  X(double, frequency, nan, "dominant frequency of y over the spectrum window")                        \
  X(double, peak_share, nan, "spectral power share of the peak (+-1 bin)")                             \
  X(double, y_std, nan, "standard deviation of y over the spectrum window")                            \
  X(double, band_amplitude, nan, "amplitude of the peak band (a sine's A)")                            \
  X(double, cost_of_locomotion, nan, "(mean P_a over metric window) / x-distance in it")               \
  X(double, cost_of_transport, nan, "(W(t1) - W(t0)) / x-distance over the metric window")             \
  X(double, mean_stroke, nan, "mean power-stroke duration in the stroke window")                       \
  X(int, steps, 0, "detach events over the whole run")                                                 \
  X(int, strokes, 0, "strokes counted in mean_stroke")                                                 \
  X(double, push_work, nan, "active work of the pushing feet over the metric window (sampled)")        \
  X(double, pull_work, nan, "active work of the pulling feet over the metric window (sampled)")        \
  X(double, pull_fraction, nan, "time-mean share of the feet attached and pulling, metric window")     \
  X(int, adhesion_detachments, 0, "feet that let go by the adhesion limit, whole run (no steps)")      \
  X(int, friction_detachments, 0, "feet that let go by the friction limit, whole run (no steps)")      \
  X(double, x_total, nan, "x(t_end) - x(0), the whole run (the paper's displacement); NaN if failed")  \
  X(int, capped_steps, 0,                                                                              \
    "steps whose events outran model.max_events: applied at the step's end (first order)")

/// Everything one run reports (fields: PODIA_RUN_MEASURES). A measure that needs a window is
/// NaN when the run failed before that window ended (or never covered it).
struct RunMeasures {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
#define PODIA_X(type, name, init, meaning) type name = init;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
};

/// Number of fields in PODIA_RUN_MEASURES.
inline constexpr int run_measure_fields = 0
#define PODIA_X(type, name, init, meaning) +1
    PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
    ;

/// All fields by name; failure and gait as their names; NaN becomes null.
nlohmann::json to_json(const RunMeasures& m);
void to_json(nlohmann::json& j, const RunMeasures& m);

/// The run's measures from its totals (run_totals.hpp, reduced on any backend) and its
/// spectrum-window y samples (`spectrum_y`: min(r.spec_n, room) of them).
/// `kernel_failure`/`failure_time`: what the integrator saw (none, nonfinite, touch or tilt,
/// and when; a NaN time means "at the last sample"). The samples' clauses are a backstop and
/// the earliest failure wins (the kernel's on a tie); then the stall clause (c) and the gait
/// rule. `direction`: e, +1 or -1.
RunMeasures finish_run(const RunTotals& r, std::span<const double> spectrum_y, double direction,
                       const Windows& w, const Rule& rule, Failure kernel_failure, double failure_time);

/// The reducer's windows and thresholds from the analysis ones, with room for the spectrum
/// window's y samples at one sample every sample_dt.
ReduceConfig reduce_config(const Windows& w, const Rule& rule);

/// Streaming reducer for one run on the host: owns the storage of the shared reducer
/// (run_totals.hpp, the code the CUDA thread runs too) and feeds it a sample every
/// Windows::sample_dt and every event while the run integrates. Stores nothing per sample
/// except y inside the spectrum window.
class RunAccumulator {
 public:
  /// `feet`: N; `direction`: e, +1 or -1; `windows`: where each measure is taken; `beta_max`:
  /// the samples' own tilt backstop (clause d), the rule's beta_max.
  RunAccumulator(int feet, double direction, const Windows& windows, double beta_max = Rule{}.beta_max);

  /// One sample at time t (times increasing). `theta`: the N foot angles (rad; NaN for a
  /// detached foot); `W`: active work so far; `clearance`: min over body points of the height
  /// above the terrain. A non-finite x, y, beta, W or clearance marks clause (a) at t and the
  /// sample is otherwise ignored; clearance <= 0 marks clause (b) at t.
  /// `push_power`, `pull_power`, `pulling`: as reduce_sample takes them (run_totals.hpp).
  void sample(double t, double x, double y, double beta, double W, std::span<const double> theta,
              double clearance, double push_power = 0.0, double pull_power = 0.0, double pulling = 0.0);

  /// An event of `foot` at time t: attach starts a power stroke, detach ends it (and counts a
  /// step); touch marks clause (b); push and pull are ignored.
  void event(double t, int foot, podia::EventKind kind);

  /// The run's measures (finish_run). The samples' tilt backstop used the beta_max given to
  /// the constructor; `rule` gives the stall and gait thresholds.
  RunMeasures finish(Failure kernel_failure, double failure_time, const Rule& rule) const;

  /// Forget the run, keeping all allocations, to accumulate the next one.
  void reset();

  int feet() const { return feet_; }
  double direction() const { return e_; }
  const Windows& windows() const { return w_; }
  /// What has been reduced so far.
  const RunTotals& totals() const { return r_; }

 private:
  int feet_;
  double e_;
  Windows w_;
  ReduceConfig rc_;
  RunTotals r_;
  std::vector<double> spectrum_y_;  // room for rc_.spectrum_cap samples
  std::vector<double> attach_t_;    // per foot, NaN until its first attach
  std::vector<double> scratch_;     // order-parameter sort buffer
};

}  // namespace podia::analysis
