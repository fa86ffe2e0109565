#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/cells.hpp"
#include "analysis/run_measures.hpp"

namespace podia {

struct SweepArgs {
  std::string config, preset, out, isa = "auto", precision = "double";
  std::string backend = "cpu";  ///< cpu, cuda, or auto (cuda when a usable GPU is present)
  std::vector<std::string> sets;
  int threads = 0;  ///< 0: every core
  int chunk = 64;
  bool resume = false, quiet = false, images = true;
};

/// What a finished sweep found, for callers that go on from it (podia reproduce).
struct SweepOutcome {
  nlohmann::json summary;                    ///< sweep.json's content
  std::vector<analysis::CellStats> cells;    ///< cell-major
  std::vector<analysis::RunMeasures> runs;   ///< run order
};

/// `podia sweep`: integrates every run, writes results.csv, cells.csv, sweep.json (+ images).
int run_sweep(const SweepArgs& a, SweepOutcome* outcome = nullptr);

}  // namespace podia
