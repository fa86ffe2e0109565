#pragma once
/// What every benchmark shares: the crawl preset at any foot count (presets/, docs/design.md, rule 5) and
/// a cache of warmed-up, verified-stable starting states, so that timed stepping sees a
/// mid-run gait (feet detaching and reattaching) instead of the start-up transient.
///
/// Everything here is plain doubles, compiled for the baseline target; only the kernel
/// benchmark bodies (kernel_bench.hpp) are compiled once per instruction set.
#include <vector>

#include "config/run_config.hpp"
#include "kernels/instance.hpp"

namespace podia::bench {

/// Warm states start at t = kWarmFrom; timed stepping runs them to kWarmTo, then starts over.
inline constexpr double kWarmFrom = 5.0, kWarmTo = 10.0;
/// The step the kernel and Odeint benchmarks use (the presets' dt).
inline constexpr double kDt = 1e-2;
/// Lanes per batch at most (AVX-512 float); each batch lane gets its own start.
inline constexpr int kMaxLanes = 16;

/// The crawl preset (docs/model.md §3) with `feet` feet (d = 1, D = N d, the preset's seed);
/// N = 2 gives the walker2 preset (two crawl-weight feet cannot stand).
RunConfig crawl_config(int feet, const char* preset = "crawl");

/// The asterias preset's scaling rule at `feet` feet (docs/model.md §7): D = 10, d = 10 / N,
/// k_p = 10 / N, F_max = mg / (0.1 N), the crawl's mg, gamma, damping and seed.
RunConfig asterias_config(int feet);

/// warm_states for the asterias rule at `feet` feet (asterias_config), chosen the same way.
const std::vector<Instance>& asterias_warm_states(int feet);

/// kMaxLanes instances of the crawl preset with `feet` feet, each integrated (scalar double,
/// located events, dt = kDt) from its own seeded start to t = kWarmFrom, chosen among the
/// seeded starts that stay alive to kWarmTo. Thread-safe; computed once per foot count.
const std::vector<Instance>& warm_states(int feet);

}  // namespace podia::bench
