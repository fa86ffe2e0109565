#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/cells.hpp"
#include "analysis/run_measures.hpp"
#include "config/sweep_config.hpp"

namespace podia {

struct SweepArgs {
  std::string config, preset, out, isa = "auto", precision = "double";
  std::string backend = "cpu";  ///< cpu, cuda, or auto (cuda when a usable GPU is present)
  std::vector<std::string> sets;
  int threads = 0;  ///< 0: every core (what no --threads means; the CLI refuses --threads < 1)
  int chunk = 64;
  bool resume = false, quiet = false, images = true;
  bool allow_large = false;  ///< lift the caps on estimated work and memory
  bool dry_run = false;      ///< resolve and check everything, print the estimate, write nothing
};

/// What a finished sweep found, for callers that go on from it (podia reproduce).
struct SweepOutcome {
  std::vector<Axis> axes;                   ///< the grid's axes (the Monte Carlo level last)
  std::optional<analysis::Limits> limits;   ///< a two-axis grid's stability limits and fits
  nlohmann::json summary;                   ///< sweep.json's content, for the record
  std::vector<analysis::CellStats> cells;   ///< cell-major
  std::vector<analysis::RunMeasures> runs;  ///< run order
};

/// `podia sweep`: integrates every run, writes results.csv, cells.csv, sweep.json (+ images).
/// Bad input throws ConfigError (exit 2) before anything is written; an I/O failure throws
/// io::IoError (exit 1) and leaves no temporary and nothing incomplete in place.
int run_sweep(const SweepArgs& a, SweepOutcome* outcome = nullptr);

/// The hidden file in a sweep folder that records what the sweep is (`--resume` compares it).
inline constexpr const char* kSweepIdentityFile = ".podia-sweep.json";

}  // namespace podia
