#pragma once
#include <string>
#include <vector>

namespace podia {

struct SimulateArgs {
  std::string preset, config, out;
  std::vector<std::string> sets;
  bool images = true, movie = false;
  bool quiet = false;
};

/// `podia simulate`: one run on the scalar reference path; writes trajectory.csv, events.csv,
/// run.json (+ run.png, run.mp4).
int run_simulate(const SimulateArgs& a);

}  // namespace podia
