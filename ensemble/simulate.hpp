#pragma once
/// One run end to end on the scalar reference path: `podia simulate`.
#include <cstdint>
#include <functional>
#include <vector>

#include "config/run_config.hpp"
#include "kernels/event_kind.hpp"
#include "kernels/instance.hpp"

namespace podia {

struct EventRecord {
  double t;
  int foot;
  EventKind kind;
};

struct SimulateResult {
  int feet = 0;
  int refine = 0;  ///< stiffness refinement j: the run stepped with dt / 2^j
  double dt_used = 0;
  std::vector<double> theta0;  ///< the initial angles used
  /// Samples every sample_dt from t = 0: t, x, y, beta, W, theta_0.., l_0.., fa_0..  (1 + 4 + 3N each)
  std::vector<double> samples;
  std::vector<EventRecord> events;
  Instance final;
  std::size_t columns() const { return std::size_t(5 + 3 * feet); }
  std::size_t rows() const { return samples.size() / columns(); }
};

/// The initial foot angles of run `run`: the configured list, or a uniform draw in
/// [-pi/3, pi/3] from (seed, run) (docs/model.md §2).
std::vector<double> initial_angles(const RunConfig& c, std::uint64_t run);

/// The initial state of run `run`.
Instance initial_state(const RunConfig& c, const std::vector<double>& theta0);

/// Integrates one run to t_end (or to its failure) and records samples and events; the
/// integrator stops at the rule's tilt backstop (rule.beta_max). `on_sample(t)`, when given,
/// is called after every sample is recorded (the Python module's progress and Ctrl-C: an
/// exception it throws ends the run there and leaves simulate); it changes no result.
SimulateResult simulate(const RunConfig& c, std::uint64_t run = 0, const analysis::Rule& rule = {},
                        const std::function<void(double t)>& on_sample = {});

/// Appends one sample row (t, x, y, beta, W, theta_n, l_n, fa_n) of state s to `out`.
void sample_row(const Model& m, const Instance& s, double t, std::vector<double>& out);

}  // namespace podia
