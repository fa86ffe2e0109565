#pragma once
/// A sweep's runs: config/sweep_config.hpp resolves and checks the document; this turns each
/// run into what the engine integrates. Each run is a pure function of (config, run): initial
/// angles of state k come from (seed, k) — every cell sees the same K starts — and
/// perturbations from (seed, run), so any subset of runs reproduces alone.
#include <cstdint>
#include <string>
#include <vector>

#include "config/sweep_config.hpp"
#include "ensemble/engine.hpp"

namespace podia {

struct SweepSpec : SweepConfig {
  /// The shared settings of each engine group (empty unless groups() > 1).
  std::vector<EngineConfig> group_engines;

  /// Everything run `run` needs.
  RunInput make(std::int64_t run) const;
  /// What every run shares (the base's; a grouped sweep's runs carry their group's).
  EngineConfig engine() const;
};

/// The paper's measure windows for t_end = 100 ([80, 100]; [50, 100] for the spectrum and the
/// strokes), scaled to another end time: the last fifth and the second half.
analysis::Windows default_windows(double t_end);

/// What the runs of config `c` share in an ensemble, with windows and a failure rule (the
/// integrator's tilt backstop is the rule's beta_max, the measures' sampling the run's sample_dt).
EngineConfig engine_config(const RunConfig& c, const analysis::Windows& w, const analysis::Rule& r);

/// Resolves and checks a sweep document (ConfigError names the field on anything wrong).
/// `base_dir` resolves a relative initial_states_file.
SweepSpec parse_sweep(const toml::table& doc, const std::string& base_dir = ".");

}  // namespace podia
