#pragma once
/// What one run needs, resolved and checked from TOML tables (a preset, a file, `--set`s).
///
/// Keys (the same in TOML and `--set key=value`, values in TOML syntax): see `model_keys()`.
/// Every bad value raises ConfigError with a one-line message that names the key.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "kernels/params.hpp"
#include "kernels/stepper.hpp"
#include "kernels/terrain.hpp"

namespace podia {

/// A bad input: one line that names the field.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What to do with a run whose dt breaks the stiffness bound (MODEL.md §6).
enum class StiffnessPolicy { refine, refuse, off };

/// Everything that fixes one run (its initial angles may still be drawn from the seed).
struct RunConfig {
  Model model;
  Terrain terrain = FlatTerrain{};
  std::vector<double> fmax;                 ///< (feet)
  std::optional<std::vector<double>> theta0;  ///< (feet); unset: drawn from the seed
  double y0 = 1.0, beta0 = 0.0;
  std::uint64_t seed = 0;
  double t_end = 100.0, dt = 0.01, sample_dt = 0.05;
  StepConfig step;
  StiffnessPolicy stiffness = StiffnessPolicy::refine;
  double stiffness_factor = 1.0;  ///< dt <= factor * min(mu/c_x, mu/c_y, I/c_b)
};

/// The names of every key a `[model]` table (or a simulate config) accepts, with a one-line help.
const std::vector<std::pair<std::string_view, std::string_view>>& model_keys();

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

/// Resolves and checks a model table into a RunConfig (unknown key, wrong list length,
/// dt <= 0, N < 1, l_min >= l_max, ... are ConfigErrors). `where` prefixes key names
/// in messages (e.g. "model.").
RunConfig resolve_run(const toml::table& model, std::string_view where = "");

/// The refinement exponent j (dt_run = dt / 2^j) that the stiffness policy gives this model,
/// or a ConfigError for StiffnessPolicy::refuse when the bound is broken.
int stiffness_refinement(const Model& m, double dt, StiffnessPolicy policy, double factor);
/// The stiffness time scale min(mu/c_x, mu/c_y, I/c_b) of MODEL.md §6.
double stiff_time(const Model& m);

/// The resolved configuration as JSON (for run.json / sweep.json).
nlohmann::json to_json(const RunConfig& c);

/// Checks that `a / dt` is a whole number of steps; returns it.
std::int64_t whole_steps(double a, double dt, std::string_view key);

}  // namespace podia
