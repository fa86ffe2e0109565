#pragma once
#include <string>
#include <vector>

#include "api/driver.hpp"

namespace podia {

struct SimulateArgs {
  std::string preset, config, out;
  std::vector<std::string> sets;
  bool images = true, movie = false;
  bool quiet = false;
  bool allow_large = false;     ///< lift the caps on estimated steps and memory
  std::string units = "model";  ///< run.png's labels: model, or asterias (the paper's Table 1: mm, s, mN)
};

/// `podia simulate`: one run on the scalar reference path; writes trajectory.csv, events.csv,
/// run.json (+ run.png, run.mp4), and reports the sweep's verdict on the run (failure clause
/// and time, gait) under the sweep's default windows and rule. A folder holding an earlier
/// run has all of that run's files replaced; a folder holding a sweep is refused.
/// `outcome`, when given, receives the run and its verdict (for callers that go on from it:
/// podia reproduce).
int run_simulate(const SimulateArgs& a, driver::RunOutput* outcome = nullptr);

}  // namespace podia
