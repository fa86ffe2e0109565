#pragma once
#include <string>
#include <vector>

namespace podia {

/// `podia stand`: the standing foot (kernels/standing_foot.hpp, docs/model.md §7). The defaults are
/// the `stand` case: mg = 0.3 (below k_p (l_o - l_min) = 0.5, so the foot can rise from rest
/// at l_min), gamma = 2 and F_max = 2 (enough inertia for the foot to reach l_max; with
/// gamma = 50 it stalls short of it, since Phi = 0 there).
struct StandArgs {
  std::string out;
  double mg = 0.3, gamma = 2.0, fmax = 2.0, t_end = 40.0, dt = 1e-3, sample_dt = 0.01;
  bool quiet = false;
};

/// One extension / contraction pair of the standing foot.
struct StandCycle {
  double start, extension, contraction;
};

struct StandOutcome {
  double mg = 0, gamma = 0, fmax = 0;
  std::vector<StandCycle> cycles;
  std::string note;  ///< why there is no cycle, when there is none
};

/// Integrates the standing foot from rest at l_min (pushing); writes DIR/trace.csv (t, l, v,
/// mode, F_a every sample_dt), DIR/cycles.csv (start, extension and contraction times) and
/// DIR/stand.json. Bad input: ConfigError naming the option.
int run_stand(const StandArgs& a, StandOutcome* outcome = nullptr);

}  // namespace podia
