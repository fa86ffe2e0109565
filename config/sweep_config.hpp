#pragma once
/// A sweep described by one TOML document, resolved and checked (all input lives in config/;
/// ensemble/sweep.hpp turns it into runs).
///
///   [model]    the keys of `podia simulate` (and `preset = "crawl"` to start from a case)
///   [sweep]    grid axes, any key whose sweep column in `podia keys` says yes:
///              `mg = {from = 0.5, to = 3, steps = 6}` or a list (strictly increasing);
///              `"rule.beta_max" = [...]` for a [measure] or [rule] key;
///              `initial_states = K` (drawn from the seed) or `initial_states_file = "states.csv"`
///   [perturb]  Monte Carlo: `theta0_std = [...]` or `fmax_std = [...]` levels, `runs` per level
///   [measure]  windows;  [rule]  thresholds (analysis/rule.hpp's lists)
///
/// Runs are numbered cell-major: run = cell * K + state, cells in row-major order of the axes
/// (the perturbation level, if any, is the last axis). Each cell's configuration is the
/// [model], [measure] and [rule] tables with the cell's axis values written in, resolved and
/// checked as one run's would be (so derived defaults such as D = N d follow a swept d).
#include <toml++/toml.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/rule.hpp"
#include "config/keys.hpp"
#include "config/run_config.hpp"

namespace podia {

/// One grid axis (or the Monte Carlo level axis).
struct Axis {
  std::string name;            ///< a model key ("mg"), "measure.KEY" or "rule.KEY"; or the level's key
  std::vector<double> values;  ///< strictly increasing
  keys::Sweep kind = keys::Sweep::lane;  ///< lane or group; the level axis is lane
};

enum class Perturb { none, theta0, fmax };

/// One cell's configuration: its run, windows and rule, and its engine group.
struct CellConfig {
  RunConfig run;
  analysis::Windows windows;
  analysis::Rule rule;
  double level = 0.0;  ///< the Monte Carlo level (0 for a grid)
};

/// A sweep as data: what every run is, before anything is integrated.
struct SweepConfig {
  toml::table model_table;  ///< [model] with its preset merged in
  toml::table measure_table, rule_table;
  RunConfig base;             ///< the [model] table resolved
  nlohmann::json model_json;  ///< for the record
  std::vector<Axis> axes;     ///< grid axes, then the perturbation level axis if any
  Perturb perturb = Perturb::none;
  int states = 1;                                ///< K runs per cell
  std::vector<std::vector<double>> state_theta;  ///< from initial_states_file (K x N), else empty
  std::vector<double> state_y0;                  ///< optional y0 per state
  std::string states_file;
  /// The files the runs depend on, by content: {"KEY": {"file": PATH, "fnv1a64": HEX}} for
  /// the config file ("config", set by the caller that read it), initial_states_file and
  /// profile_file. A sweep's identity records it; --resume refuses a file whose hash changed.
  nlohmann::json inputs = nlohmann::json::object();
  analysis::Windows windows;  ///< the base's (every cell's unless an axis changes them)
  analysis::Rule rule;
  std::uint64_t id = 0;  ///< names this resolved sweep (its copies share it)

  std::int64_t cells() const;
  std::int64_t runs() const { return cells() * states; }
  /// The axis values of a cell, one per axis.
  std::vector<double> coords(std::int64_t cell) const;
  /// The cell's configuration, resolved and checked.
  CellConfig cell(std::int64_t cell) const;
  /// Engine groups: runs in different groups need different shared settings (dt, t_end,
  /// terrain, windows, rule). 1 unless a group key is an axis.
  std::int64_t groups() const;
  /// The group of a cell (0 .. groups() - 1), and one cell of each group.
  std::int64_t group_of(std::int64_t cell) const;
  std::int64_t first_cell_of_group(std::int64_t group) const;
  nlohmann::json to_json() const;
};

/// The most runs a sweep may have.
inline constexpr std::int64_t max_sweep_runs = std::int64_t(1) << 40;

/// Builds the layered sweep table: preset text, then a file, then `--set`s (a bare key
/// means model.KEY).
toml::table sweep_table(const std::string& preset, const std::string& file,
                        const std::vector<std::string>& sets);
/// The same, with the config given as TOML text (`origin` names it in messages) instead of a file.
toml::table sweep_table_text(const std::string& preset, std::string_view text, std::string_view origin,
                             const std::vector<std::string>& sets);
/// The rest of sweep_table, for a document layered elsewhere (a boundary's): records the axes'
/// written order, then applies the `--set`s.
toml::table finish_sweep_table(toml::table t, const std::vector<std::string>& sets);
/// Builds the layered run table of `podia simulate`: preset, then file, then `--set`s.
toml::table run_table(const std::string& preset, const std::string& file,
                      const std::vector<std::string>& sets);

/// Resolves and checks a sweep document (ConfigError names the field on anything wrong).
/// `base_dir` resolves a relative initial_states_file.
SweepConfig parse_sweep_config(const toml::table& doc, const std::string& base_dir = ".");

/// Reads an initial-states CSV for `feet` feet: columns theta_0..theta_{N-1} in any order and
/// an optional y0; every cell a finite number (a UTF-8 BOM and CRLF line ends are accepted).
/// Read through io::read_input (a read error is an io::IoError); `fnv1a64`, if given, gets the
/// file's content hash.
std::vector<std::vector<double>> read_initial_states(const std::string& path, int feet,
                                                     std::vector<double>& y0, std::string* fnv1a64 = nullptr);

}  // namespace podia
