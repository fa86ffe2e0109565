#pragma once
// Failure rule, gait rule and measure windows (docs/model.md §4). Every threshold is a parameter
// with the paper-run default, and both structs serialise so each result can record them.
//   a run fails when (a) its state stops being finite            -> Failure::nonfinite
//                    (b) a body point's height above terrain <= 0  -> Failure::touch
//                    (c) mean speed along e over the metric window < stall_speed -> stall
//                    (d) |beta| > beta_max                         -> Failure::tilt
//   gait: unstable if failed; bounce if mean p over the metric window >= bounce_p; else crawl.
#include <nlohmann/json.hpp>
#include <numbers>
#include <string_view>

namespace podia::analysis {

/// The measure windows and the order parameter's gap, each key declared once (the columns of
/// kernels/model_keys.hpp: key, type, default, check, sweep, unit, shown, meaning). Windows are
/// inclusive, in model time; `podia sweep` scales the defaults to t_end (the last fifth and the
/// second half: ensemble/sweep.hpp default_windows).
#define PODIA_WINDOW_KEYS(X)                                                                              \
  X(metric_from, double, 80.0, ge(0), group, "T", "0.8 t_end",                                            \
    "start of the metric window (speed, height, p, cost)")                                                \
  X(metric_to, double, 100.0, ge(0), group, "T", "t_end", "end of the metric window")                     \
  X(spectrum_from, double, 50.0, ge(0), group, "T", "0.5 t_end", "start of the vertical-spectrum window") \
  X(spectrum_to, double, 100.0, ge(0), group, "T", "t_end", "end of the vertical-spectrum window")        \
  X(stroke_from, double, 50.0, ge(0), group, "T", "0.5 t_end", "start of the power-stroke window")        \
  X(stroke_to, double, 100.0, ge(0), group, "T", "t_end", "end of the power-stroke window")               \
  X(order_eps, double, std::numbers::pi / 50, open(0, std::numbers::pi), group, "rad",                    \
    "pi/50 x min(1, 10/N)", "order parameter: a gap wider than this starts a new cluster")

/// The thresholds of the failure and gait rules, each declared once (as above).
#define PODIA_RULE_KEYS(X)                                                              \
  X(stall_speed, double, 0.05, ge(0), group, "L/T", "",                                 \
    "clause (c): a mean speed along e below this is a stall")                           \
  X(beta_max, double, 0.5, open(0, std::numbers::pi), group, "rad", "",                 \
    "clause (d): |beta| above this is a tilt failure (the integrator stops there too)") \
  X(bounce_p, double, 0.8, closed(0, 1), group, "-", "", "gait: a mean p at or above this is a bounce")

/// Where each measure is taken. `sample_dt` is not a key of its own here: it is the run's
/// `sample_dt` (config/run_config.hpp), copied in by the ensemble's engine_config.
struct Windows {
#define PODIA_WINDOW_MEMBER(key, type, def, ...) type key = def;
  PODIA_WINDOW_KEYS(PODIA_WINDOW_MEMBER)
#undef PODIA_WINDOW_MEMBER
  double sample_dt = 0.05;  ///< measure sampling interval: the run's sample_dt
};

/// Thresholds of the failure and gait rules.
struct Rule {
#define PODIA_RULE_MEMBER(key, type, def, ...) type key = def;
  PODIA_RULE_KEYS(PODIA_RULE_MEMBER)
#undef PODIA_RULE_MEMBER
};

/// Which clause failed a run (none when it is stable).
enum class Failure { none, nonfinite, touch, stall, tilt };  // clauses -, a, b, c, d
/// The verdict on a run.
enum class Gait { unstable, crawl, bounce };

/// Lower-case name of a failure clause ("none", "nonfinite", "touch", "stall", "tilt").
constexpr std::string_view to_string(Failure f) {
  switch (f) {
    case Failure::none:
      return "none";
    case Failure::nonfinite:
      return "nonfinite";
    case Failure::touch:
      return "touch";
    case Failure::stall:
      return "stall";
    case Failure::tilt:
      return "tilt";
  }
  return "?";
}

/// Lower-case name of a gait ("unstable", "crawl", "bounce").
constexpr std::string_view to_string(Gait g) {
  switch (g) {
    case Gait::unstable:
      return "unstable";
    case Gait::crawl:
      return "crawl";
    case Gait::bounce:
      return "bounce";
  }
  return "?";
}

/// The windows as a JSON object, one key per field (same names as the struct).
nlohmann::json to_json(const Windows& w);
/// The rule as a JSON object, one key per field (same names as the struct).
nlohmann::json to_json(const Rule& r);

/// nlohmann's ADL hooks, so `json j = windows;` and `j.get<Rule>()` work; a missing key
/// keeps its default.
void to_json(nlohmann::json& j, const Windows& w);
void from_json(const nlohmann::json& j, Windows& w);
void to_json(nlohmann::json& j, const Rule& r);
void from_json(const nlohmann::json& j, Rule& r);

}  // namespace podia::analysis
