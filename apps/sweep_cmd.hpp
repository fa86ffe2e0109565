#pragma once
#include <string>
#include <vector>

namespace podia {

struct SweepArgs {
  std::string config, preset, out, isa = "auto", precision = "double";
  std::string backend = "cpu";  ///< cpu, cuda, or auto (cuda when a usable GPU is present)
  std::vector<std::string> sets;
  int threads = 0;  ///< 0: every core
  int chunk = 64;
  bool resume = false, quiet = false, images = true;
};

/// `podia sweep`: integrates every run, writes results.csv, cells.csv, sweep.json (+ images).
int run_sweep(const SweepArgs& a);

}  // namespace podia
