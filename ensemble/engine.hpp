#pragma once
/// The ensemble engine: runs -> lanes -> batches -> chunks -> threads.
///
/// A chunk is a contiguous slice of runs with the same foot count and terrain. Its runs are
/// ordered by stiffness refinement (so a batch's lanes usually share a step length), packed W
/// at a time into lane vectors (the last batch padded with a copy whose result is dropped),
/// integrated to t_end and reduced to measures while they run: no trajectory is stored.
/// Chunks go to TBB threads; every run's result depends only on the run, never on its
/// neighbours, the chunk size or the thread count.
///
/// The instruction set is chosen once (`best_isa`), at the top (docs/design.md, rule 4): each SIMD width
/// is compiled in its own translation unit with its own flags, and only lane-vector code lives
/// there; everything in plain doubles is built here, for the baseline target.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "analysis/rule.hpp"
#include "analysis/run_measures.hpp"
#include "ensemble/driver.hpp"
#include "kernels/instance.hpp"
#include "kernels/params.hpp"
#include "kernels/stepper.hpp"
#include "kernels/terrain.hpp"

namespace podia {

/// What every run of an ensemble shares.
struct EngineConfig {
  int feet = 10;
  Terrain terrain = FlatTerrain{};
  StepConfig step;
  double dt = 0.01;
  double t_end = 100.0;
  analysis::Windows windows;
  analysis::Rule rule;
};

/// The clock of every run of an ensemble (driver.hpp `make_clock`): whole steps to t_end and
/// samples on step ends where t_end and sample_dt are multiples of dt, else a shorter last step
/// and dense samples. The one derivation, for every backend.
inline Clock engine_clock(const EngineConfig& cfg) {
  return make_clock(cfg.dt, cfg.t_end, cfg.windows.sample_dt);
}

/// One run, resolved: constants, initial state and its step refinement j (dt / 2^j).
struct RunInput {
  Model model;
  Instance initial;
  int refine = 0;
  /// The settings this run shares with its group, when a sweep varies them (dt, t_end,
  /// terrain, windows, rule); null: the ensemble's. Runs of one group integrate together.
  const EngineConfig* engine = nullptr;
};

/// The work of one chunk handed to a lane-vector implementation. Plain arrays only (see above).
struct ChunkJob {
  const EngineConfig* cfg;
  int runs;
  const Model* models;            ///< (runs)
  const Instance* initial;        ///< (runs)
  const int* refine;              ///< (runs)
  const int* order;               ///< (runs) the order to pack them in
  analysis::RunAccumulator* acc;  ///< (runs) fed with samples and events (sampler.hpp)
  double* fail;                   ///< (runs) FailBits on return
  double* fail_time;              ///< (runs)
  double* theta;                  ///< scratch (16 lanes x feet)
};

/// The failure clause an integrator's FailBits (kernels/state.hpp) stand for.
analysis::Failure kernel_failure(double fail_bits);

enum class Isa { scalar, sse2, avx2, avx512 };
enum class Precision { f64, f32 };

std::string to_string(Isa);
/// Parses "auto|scalar|sse2|avx2|avx512"; auto picks the widest this CPU runs.
Isa parse_isa(const std::string& name);
/// The widest instruction set both compiled in and supported by this CPU.
Isa best_isa();
/// Lanes per vector for an instruction set and precision.
int lane_width(Isa, Precision);

using ChunkFn = void (*)(const ChunkJob&);
/// The implementation for an instruction set and precision (throws if not compiled in).
ChunkFn chunk_function(Isa, Precision);

/// Settings of one ensemble run.
struct EngineOptions {
  Isa isa = Isa::scalar;
  Precision precision = Precision::f64;
  int threads = 1;
  int chunk = 64;  ///< runs per chunk (a multiple of the lane width is best)
};

/// Integrates runs [first, first + count): `make(run)` builds each run's input, and `done`
/// receives every block of consecutive finished runs, in run order, as they complete
/// (one chunk each; at most threads x 16 chunks in flight: memory stays O(threads x chunk)).
void run_ensemble(
    const EngineConfig& cfg, const EngineOptions& opt, std::int64_t first, std::int64_t count,
    const std::function<RunInput(std::int64_t)>& make,
    const std::function<void(std::int64_t first, std::span<const analysis::RunMeasures>)>& done);

}  // namespace podia
