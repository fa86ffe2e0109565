#pragma once
// Failure rule, gait rule and measure windows (MODEL.md §4). Every threshold is a parameter
// with the paper-run default, and both structs serialise so each result can record them.
//   a run fails when (a) its state stops being finite            -> Failure::nonfinite
//                    (b) a body point's height above terrain <= 0  -> Failure::touch
//                    (c) mean speed along e over the metric window < stall_speed -> stall
//                    (d) |beta| > beta_max                         -> Failure::tilt
//   gait: unstable if failed; bounce if mean p over the metric window >= bounce_p; else crawl.
#include <numbers>
#include <string_view>

#include <nlohmann/json.hpp>

namespace podia::analysis {

/// Time windows (inclusive, in model time units) over which the measures are taken.
struct Windows {
  double metric_from = 80, metric_to = 100;     ///< speed, height, p, cost
  double spectrum_from = 50, spectrum_to = 100; ///< vertical spectrum of y
  double stroke_from = 50, stroke_to = 100;     ///< power-stroke durations
  double sample_dt = 0.05;                      ///< measure sampling interval
  double order_eps = std::numbers::pi / 50;     ///< order-parameter cluster gap eps
};

/// Thresholds of the failure and gait rules.
struct Rule {
  double stall_speed = 0.05;  ///< clause (c): mean speed along e below this is a stall
  double beta_max = 0.5;      ///< clause (d): |beta| above this (rad) is a tilt failure
  double bounce_p = 0.8;      ///< gait: mean p at or above this is a bounce
};

/// Which clause failed a run (none when it is stable).
enum class Failure { none, nonfinite, touch, stall, tilt };  // clauses -, a, b, c, d
/// The verdict on a run.
enum class Gait { unstable, crawl, bounce };

/// Lower-case name of a failure clause ("none", "nonfinite", "touch", "stall", "tilt").
constexpr std::string_view to_string(Failure f) {
  switch (f) {
    case Failure::none: return "none";
    case Failure::nonfinite: return "nonfinite";
    case Failure::touch: return "touch";
    case Failure::stall: return "stall";
    case Failure::tilt: return "tilt";
  }
  return "?";
}

/// Lower-case name of a gait ("unstable", "crawl", "bounce").
constexpr std::string_view to_string(Gait g) {
  switch (g) {
    case Gait::unstable: return "unstable";
    case Gait::crawl: return "crawl";
    case Gait::bounce: return "bounce";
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
