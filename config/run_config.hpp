#pragma once
/// What one run needs, resolved and checked from TOML tables (a preset, a file, `--set`s).
///
/// Keys (the same in TOML and `--set key=value`, values in TOML syntax): the model's
/// (kernels/model_keys.hpp) and the run's (PODIA_RUN_KEYS below), one declaration each;
/// `podia keys` prints them all. Every bad value raises ConfigError with a one-line message
/// that names the key and the range it broke.
#include <toml++/toml.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/rule.hpp"
#include "config/keys.hpp"
#include "kernels/params.hpp"
#include "kernels/stepper.hpp"
#include "kernels/terrain.hpp"

namespace podia {

/// The ground's shape (its parameters are keys of their own).
enum class TerrainKind { flat, wavy, stairs, profile, rough };
/// How events are handled inside a step (docs/model.md §6).
enum class EventsMode { located, step_end };
/// What to do with a run whose dt breaks the stiffness bound (docs/model.md §6).
enum class StiffnessPolicy { refine, refuse, off };
/// Whether the kinks of the force profile Phi end sub-steps (docs/model.md "Scheme").
enum class KinksMode { located, ignored };
/// Where the step after a located event starts (docs/model.md, "Where the next step starts").
enum class AfterEvent { restart, grid };
/// When an attached foot switches between push and pull (docs/model.md, "The push/pull switch"):
/// hysteresis keeps its mode until e sin theta_n is model.switch_band past 0 the other way; step
/// switches on the sign itself (band 0), where a foot held on sin theta_n = 0 switches once a step.
enum class SwitchRule { hysteresis, step };
// The trial's integrator is podia::Scheme (kernels/stepper.hpp): etd4 | rk4.

using PerFoot = std::vector<double>;                    ///< (feet); one value is every foot's
using FootAngles = std::optional<std::vector<double>>;  ///< (feet); unset: drawn from the seed

/// The keys of one run beyond the model's constants, declared once (columns as in
/// kernels/model_keys.hpp: key, type, default, check, sweep, unit, shown, meaning).
#define PODIA_RUN_KEYS(X)                                                                                    \
  X(fmax, PerFoot, {1.0}, ge(0), lane, "F", "1", "peak active force F_max: one number, or one per foot")     \
  X(fmax_share, double, 0.0, between(0, 1), lane, "-", "0 (off)",                                            \
    "Table 1's rule: when > 0, F_max = mg / (share N) for every foot, over fmax (share: of the feet that "   \
    "carry the weight)")                                                                                     \
  X(theta0, FootAngles, std::nullopt, open(-std::numbers::pi / 2, std::numbers::pi / 2), fixed, "rad",       \
    "drawn from seed", "initial foot angles, a list of N (default: uniform in [-pi/3, pi/3] from seed)")     \
  X(y0, double, 1.0, gt(0), lane, "L", "", "initial height above the terrain at x = 0")                      \
  X(beta0, double, 0.0, open(-std::numbers::pi / 2, std::numbers::pi / 2), lane, "rad",                      \
    "0 (atan(h/w) on stairs)", "initial tilt")                                                               \
  X(seed, std::uint64_t, 0, between(0, 9007199254740992.0), lane, "-", "", "seed of the initial-angle draw") \
  X(t_end, double, 100.0, gt(0), group, "T", "", "end time")                                                 \
  X(dt, double, 0.01, gt(0), group, "T", "", "base time step")                                               \
  X(sample_dt, double, 0.05, gt(0), group, "T", "",                                                          \
    "sampling interval of the outputs and the measures (any; dense output between steps)")                   \
  X(terrain, TerrainKind, TerrainKind::flat, choice("flat|wavy|stairs|profile|rough"), fixed, "-", "",       \
    "the ground's shape (profile and rough: CPU only)")                                                      \
  X(wave_amplitude, double, 0.2, ge(0), group, "L", "", "wavy: a in y = a sin(2 pi x / lambda)")             \
  X(wave_length, double, 1.0, gt(0), group, "L", "", "wavy: lambda")                                         \
  X(stair_width, double, 5.0, gt(0), group, "L", "", "stairs: tread width w")                                \
  X(stair_height, double, 0.5, ge(0), group, "L", "", "stairs: riser height h")                              \
  X(profile_file, std::string, "", choice(""), fixed, "-", "none",                                           \
    "profile: a CSV of x,y rows (piecewise linear, x strictly increasing, level beyond its ends)")           \
  X(rough_rms, double, 0.1, ge(0), group, "L", "", "rough: RMS height of the seeded random ground")          \
  X(rough_length, double, 1.0, gt(0), group, "L", "",                                                        \
    "rough: correlation length (Gaussian correlation exp(-r^2 / (2 length^2)))")                             \
  X(rough_extent, double, 300.0, gt(0), group, "L", "",                                                      \
    "rough: the ground spans x in [-extent, extent], level beyond")                                          \
  X(rough_seed, std::uint64_t, 0, between(0, 9007199254740992.0), group, "-", "",                            \
    "rough: seed of the ground's random modes")                                                              \
  X(events, EventsMode, EventsMode::located, choice("located|step-end"), fixed, "-", "",                     \
    "located: events found inside each step (second order); step-end: at step ends (first order, for "       \
    "comparison)")                                                                                           \
  X(max_events, int, 100, between(1, 1000), group, "-", "",                                                  \
    "located events per lane per step before step-end handling")                                             \
  X(scheme, Scheme, Scheme::etd4, choice("etd4|rk4"), fixed, "-", "",                                        \
    "etd4: exponential RK4, the damping exact (no damping step limit); rk4: classical RK4 (for "             \
    "comparison)")                                                                                           \
  X(kinks, KinksMode, KinksMode::located, choice("located|ignored"), fixed, "-", "",                         \
    "located: sub-steps end where a foot's force profile kinks (l_min, the peak); ignored: stepped across")  \
  X(after_event, AfterEvent, AfterEvent::restart, choice("restart|grid"), fixed, "-", "",                    \
    "restart: a located event ends its step and a full dt starts there; grid: steps stay on k dt, the "      \
    "rest of a step after an event a sub-step of its own (the previous scheme, for comparison)")             \
  X(switch_rule, SwitchRule, SwitchRule::hysteresis, choice("hysteresis|step"), fixed, "-", "",              \
    "the push/pull switch: hysteresis (a foot keeps its mode until e sin theta is model.switch_band past "   \
    "0 the other way), step (on the sign: a foot held on sin theta = 0 switches once a step; for "           \
    "comparison)")                                                                                           \
  X(stiffness, StiffnessPolicy, StiffnessPolicy::refine, choice("refine|refuse|off"), fixed, "-", "",        \
    "when dt breaks the stiffness bound: refine (dt / 2^j), refuse, or off")                                 \
  X(stiffness_factor, double, 1.0, gt(0), lane, "-", "",                                                     \
    "the stiffness bound: dt <= factor * min(mu/c_x, mu/c_y, I/c_b) (rk4), factor * sqrt(mu / (N k_p)) "     \
    "(etd4)")

/// A ground profile as read from its file: the x and y columns, and the file's content hash.
struct GroundProfile {
  std::shared_ptr<const std::vector<double>> x, y;
  std::string fnv1a64;  ///< io::fnv1a64_hex of the file's bytes (a sweep's identity records it)
};

/// Everything that fixes one run (its initial angles may still be drawn from the seed): the
/// model, then one member per run key.
struct RunConfig {
  Model model;
#define PODIA_RUN_MEMBER(key, type, def, ...) type key = def;
  PODIA_RUN_KEYS(PODIA_RUN_MEMBER)
#undef PODIA_RUN_MEMBER
  /// terrain "profile": profile_file's rows, read once by resolve_run (copies share them)
  GroundProfile profile;
};

/// The terrain the run's terrain keys describe.
Terrain make_terrain(const RunConfig& c);
/// The integrator's settings: the events keys, and the rule's beta_max as the tilt backstop.
StepConfig step_config(const RunConfig& c, const analysis::Rule& rule);

/// Parses TOML text; a syntax error becomes a ConfigError naming `origin` and the line.
toml::table parse_toml(std::string_view text, std::string_view origin);
/// Reads and parses a TOML file.
toml::table parse_toml_file(const std::string& path);
/// The parsed TOML of preset `name` (its text as looked up by the caller), or a ConfigError
/// naming --preset and the `known` names of that `kind` when there is none.
toml::table preset_table(std::string_view name, std::optional<std::string_view> text,
                         const std::vector<std::string_view>& known, std::string_view kind);
/// Overrides `into` with every key of `from` (tables merge recursively).
void merge_into(toml::table& into, const toml::table& from);
/// Applies one `--set key=value` (dotted keys reach nested tables; the value is TOML).
void apply_set(toml::table& into, std::string_view assignment);

/// Resolves and checks a model table into a RunConfig (an unknown key, a value outside its
/// range, a wrong list length, l_min >= l_max, ... are ConfigErrors). `where` prefixes key
/// names in messages (e.g. "model."). A "profile" ground's file is read here (io::read_input);
/// `same_ground`, a config resolved from the same document, lends its rows instead when its
/// profile_file is the same (a sweep's cells share the base's, never a stale read).
RunConfig resolve_run(const toml::table& model, std::string_view where = "",
                      const RunConfig* same_ground = nullptr);

/// The measure windows of a run ending at t_end: the paper's for t_end = 100 ([80, 100];
/// [50, 100] for the spectrum and the strokes), scaled to another end time (the last fifth,
/// the second half), then the keys of `table` (a [measure] table; may be null), checked to
/// lie inside [0, t_end]. `sample_dt` is the run's. The order parameter's gap defaults to
/// pi/50 for up to 10 feet and pi/50 x 10/N above (docs/model.md §4, "Many feet"), so that a
/// thousand feet's clusters are told apart as ten feet's are.
analysis::Windows resolve_windows(const toml::table* table, double t_end, double sample_dt, int feet = 10);
/// The failure and gait rule: the defaults, then the keys of `table` (a [rule] table; may be null).
analysis::Rule resolve_rule(const toml::table* table);

/// A simulate config: the model table, with optional [measure] and [rule] tables in it.
struct SimulateConfig {
  RunConfig run;
  analysis::Windows windows;
  analysis::Rule rule;
};
SimulateConfig resolve_simulate(const toml::table& doc);

/// The refinement exponent j (dt_run = dt / 2^j) that the stiffness policy gives this model
/// under the damping bound (classical RK4's), or a ConfigError for StiffnessPolicy::refuse
/// when the bound is broken.
int stiffness_refinement(const Model& m, double dt, StiffnessPolicy policy, double factor);
/// The same for a run, under its scheme's bound (`stiff_time(c)`): what the engine uses.
int stiffness_refinement(const RunConfig& c);
/// The damping time scale min(mu/c_x, mu/c_y, I/c_b) of docs/model.md §6: what limits an explicit
/// scheme (rk4).
double stiff_time(const Model& m);
/// The feet's time scale sqrt(mu / (N k_p)): what still limits etd4, which integrates the
/// damping exactly (docs/model.md "Scheme"); infinite with k_p = 0.
double spring_time(const Model& m);
/// The time scale the run's scheme is bound by: stiff_time(model) for rk4, spring_time(model)
/// for etd4.
double stiff_time(const RunConfig& c);

/// The resolved configuration as JSON (for run.json / sweep.json): one member per key.
nlohmann::json to_json(const RunConfig& c);

/// Checks that `a / dt` is not absurdly many steps (or samples); returns it (need not be whole).
double run_steps(double a, double dt, std::string_view key);

/// The most halvings the stiffness policy `refine` makes (dt / 2^j, j <= this).
inline constexpr int max_refinement = 20;

/// The largest number of steps a run may take (t_end / dt): beyond it a run is refused.
inline constexpr double max_run_steps = 1e12;

}  // namespace podia
