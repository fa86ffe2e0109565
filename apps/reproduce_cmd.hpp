#pragma once
#include <string>
#include <vector>

namespace podia {

struct ReproduceArgs {
  std::string out;
  bool quick = false;  ///< coarse grids and fewer runs: seconds, not the full study
  int threads = 0;
  bool movies = false;  ///< the movies of S1-S9 (off the study's critical path unless asked)
  bool sensitivity =
      false;  ///< also every claim under each open choice (docs/reproduce.md), at the quick sizes
  std::vector<std::string> sets;  ///< `--set`s applied to every run and sweep (--sensitivity's variants)
  std::string units = "model";    ///< the runs' figures: model, or asterias (the paper's Table 1 units)
};

/// How many runs each study of the report takes (docs/reproduce.md). The quick grids are
/// subsets of the full ones and its random starts the first of the full's (state k is the k-th
/// draw from the seed), so a quick estimate rests on a subset of the full study's runs.
struct ReproduceSizes {
  double level = 0.95;  ///< interval level (quick: 0.99, so that its calls are conservative)
  int starts = 400;     ///< random starts at F_max = 1 and at 1.35
  int mc_runs = 100;    ///< runs a noise level in the robustness studies
  int states = 16;      ///< initial states a phase-plane cell
  int replicates = 1000;
  int mg_steps = 21, fmax_steps = 31, gamma_steps = 19;  ///< 0.125, 0.1 and 5 apart
};
ReproduceSizes reproduce_sizes(bool quick);

/// `podia reproduce`: every claim of the paper (analysis/claims.hpp) beside the runs that test
/// it, with run counts, estimates, intervals and verdicts, in DIR/REPORT.md.
int run_reproduce(const ReproduceArgs& a);

}  // namespace podia
