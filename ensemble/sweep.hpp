#pragma once
/// A sweep: the runs one study needs, described by one TOML document.
///
///   [model]    the keys of `podia simulate` (and `preset = "crawl"` to start from a case)
///   [sweep]    grid axes, any numeric model key: `mg = {from = 0.5, to = 3, steps = 6}` or a list;
///              `initial_states = K` (drawn from the seed) or `initial_states_file = "states.csv"`
///              (columns theta_0..theta_{N-1}, optional y0; one initial state a row)
///   [perturb]  Monte Carlo: `theta0_std = [...]` (fractions of theta_max = pi/3) or
///              `fmax_std = [...]` (fractions of F_max) levels, `runs` per level
///   [measure]  windows (analysis::Windows keys);  [rule]  thresholds (analysis::Rule keys)
///
/// Runs are numbered cell-major: run = cell * K + state, cells in row-major order of the axes
/// (the perturbation level, if any, is the last axis). Each run is a pure function of
/// (config, run): initial angles of state k come from (seed, k) — every cell sees the same K
/// starts — and perturbations from (seed, run), so any subset of runs reproduces alone.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "analysis/rule.hpp"
#include "config/run_config.hpp"
#include "ensemble/engine.hpp"

namespace podia {

struct Axis {
  std::string name;
  std::vector<double> values;
};

enum class Perturb { none, theta0, fmax };

struct SweepSpec {
  RunConfig base;                 ///< the [model] table resolved
  nlohmann::json model_json;      ///< for the record
  std::vector<Axis> axes;         ///< grid axes, then the perturbation level axis if any
  Perturb perturb = Perturb::none;
  int states = 1;                 ///< K runs per cell
  std::vector<std::vector<double>> state_theta;  ///< from initial_states_file (K x N), else empty
  std::vector<double> state_y0;                  ///< optional y0 per state
  std::string states_file;
  analysis::Windows windows;
  analysis::Rule rule;

  std::int64_t cells() const;
  std::int64_t runs() const { return cells() * states; }
  /// The axis values of a cell, one per axis.
  std::vector<double> coords(std::int64_t cell) const;
  /// Everything run `run` needs.
  RunInput make(std::int64_t run) const;
  /// What every run shares.
  EngineConfig engine() const;
  nlohmann::json to_json() const;
};

/// The paper's measure windows for t_end = 100 ([80, 100]; [50, 100] for the spectrum and the
/// strokes), scaled to another end time: the last fifth and the second half.
analysis::Windows default_windows(double t_end);

/// What the runs of config `c` share in an ensemble, with windows and a failure rule (the
/// integrator's tilt backstop is the rule's beta_max).
EngineConfig engine_config(const RunConfig& c, const analysis::Windows& w, const analysis::Rule& r);

/// Builds the layered sweep table: preset text, then a file, then `--set`s.
toml::table sweep_table(const std::string& preset, const std::string& file, const std::vector<std::string>& sets);

/// Resolves and checks a sweep document (ConfigError names the field on anything wrong).
/// `base_dir` resolves a relative initial_states_file.
SweepSpec parse_sweep(const toml::table& doc, const std::string& base_dir = ".");

}  // namespace podia
