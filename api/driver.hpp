#pragma once
/// The one driver of a sweep and of a run, in memory: layered config -> SweepSpec -> backend
/// -> measures -> cells, limits and the summary (a sweep); layered config -> run -> the
/// sweep's verdict on it (a run). `podia sweep` and `podia simulate`, the C++ library
/// (<podia/podia.hpp>) and the Python module all call these, so their numbers are the same by
/// construction; the commands add the files, the checkpoint, the lock and the images.
/// Nothing here prints.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/cells.hpp"
#include "analysis/run_measures.hpp"
#include "backend/backend.hpp"
#include "config/run_config.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/simulate.hpp"
#include "ensemble/sweep.hpp"
#include "study/boundary.hpp"

namespace podia::driver {

/// The work a command or a library call is about to do, estimated before it starts; refused
/// over a cap unless the caller allows large work (`--allow-large`, `allow_large`).
struct Estimate {
  double run_steps = 0;  ///< integrator steps over every run
  double bytes = 0;      ///< memory kept (samples, results)
  double step_cost = 1;  ///< one step's work in ten-foot steps (`step_cost`), for the time
};

/// The work of one step of N feet in ten-foot steps: N / 10 feet, each dearer as N grows,
/// because the events a step grow like N and each located one is a pass over all the feet:
/// (N / 10) (1 + (N - 10) / 6) for N >= 10: 13, 160, 1480 and 16600 at N = 30, 100, 300 and
/// 1000. The `many-feet` sweeps (4 starts, t = 100, one thread, half the lanes empty, Dec 20)
/// took 8.3 us, 30 us, 230 us and 2.4 ms an instance-step there: 83, 305, 2300 and 24000
/// ten-foot steps of 1e-7 s. An estimate within a few times, as the rest of this one.
inline double step_cost(int feet) {
  const double n = double(feet);
  return n / 10.0 * (n > 10 ? 1.0 + (n - 10.0) / 6.0 : 1.0);
}
/// "5.6e+07 integrator steps (about 5.6 s on one core) and 191 KB of memory".
std::string describe(const Estimate& e);

/// The warning `podia sweep` and `podia simulate` print when `runs` runs (`steps` steps in all)
/// outran model.max_events; `who` names the command, `where` the count's place in its output.
std::string capped_warning(const std::string& who, std::int64_t runs, std::int64_t steps,
                           const std::string& where);
/// Throws ConfigError naming the estimate and `--allow-large` when it is over the caps:
/// `max_steps` steps or `max_bytes` bytes. `what` says what is estimated ("sweep of 36 runs").
void check_estimate(const std::string& what, const Estimate& e, double max_steps, double max_bytes,
                    bool allow_large);
/// Integrator steps a core does in a second, for the time estimate (AVX-512 double on this
/// project's 2-core machine, BENCHMARKS.md: about 1e7; a slower machine takes longer).
inline constexpr double kRunStepsPerCoreSecond = 1e7;

/// The caps of a sweep (1e11 steps is hours on a workstation; 8 GB of results is rank 0's whole
/// memory) and of a run (2e9 steps is minutes on one core; 4 GB of samples): ConfigError over them.
void check_sweep_caps(const SweepSpec& spec, bool allow_large);
/// Throws ConfigError when `e.bytes` is more than this machine's physical memory: checked by
/// every caps check above, `--allow-large` or not (it lifts the caps, not the memory).
void check_fits_memory(const std::string& what, const Estimate& e);
void check_run_caps(const RunConfig& cfg, bool allow_large);
/// A sweep's estimate: every run's steps, and rank 0's results in memory.
Estimate sweep_estimate(const SweepSpec& spec);

/// What a sweep is made of, as `podia sweep` takes it: the layers (preset < config < sets) and
/// where to run it. None of threads, chunk, isa and backend changes a result.
/// The most worker threads and the largest chunk a sweep may ask for (more is refused, not
/// clamped: a typo of 65537 threads is named, not obeyed).
inline constexpr int max_threads = 1024;
inline constexpr int max_chunk = 1 << 20;

struct SweepRequest {
  std::string preset;             ///< a sweep preset, or empty
  std::string config;             ///< a TOML file, or empty
  std::string config_text;        ///< or the config as TOML text (used when `config` is empty)
  std::vector<std::string> sets;  ///< "key=value" (TOML values), applied last; a bare key means model.KEY
  std::string isa = "auto", precision = "double";
  std::string backend = "cpu";  ///< cpu, cuda or auto
  int threads = 0;              ///< 0: every core
  int chunk = 64;
};

/// A sweep resolved and checked, ready to run.
struct PreparedSweep {
  SweepSpec spec;
  EngineOptions opt;
};

/// Layers and checks a request (ConfigError names the key on anything wrong).
PreparedSweep prepare_sweep(const SweepRequest& r);

/// What a sweep's runs add up to.
struct SweepFindings {
  std::vector<analysis::CellStats> cells;  ///< cell-major
  nlohmann::json summary;                  ///< {"failed", "bounce", "crawl"}: run counts
  nlohmann::json limits;                   ///< the stability limits of a 2-axis grid; null otherwise
  std::optional<analysis::Limits> curves;  ///< the same limits, typed
};

/// Cells, counts and limits of the runs of `spec` (all of them, in run order).
SweepFindings analyse_sweep(const SweepSpec& spec, std::span<const analysis::RunMeasures> runs);

/// sweep.json: the resolved sweep, the request, where it ran, the findings and the timing.
nlohmann::json sweep_metadata(const SweepRequest& r, const SweepSpec& spec, const Backend& backend,
                              const SweepFindings& f, std::int64_t resumed_runs, double wall_seconds);

/// results.csv and cells.csv as text, exactly as `podia sweep` writes them.
std::string results_csv(const SweepSpec& spec, std::span<const analysis::RunMeasures> runs);
std::string cells_csv(const SweepSpec& spec, std::span<const analysis::CellStats> cells);

/// A finished sweep, in memory.
struct SweepOutput {
  PreparedSweep prepared;
  std::vector<analysis::RunMeasures> runs;  ///< run order
  SweepFindings findings;
  nlohmann::json metadata;  ///< sweep.json's content
};

/// Runs every run of a sweep in this process (no MPI ranks), without writing anything.
/// `progress(done, total)` is called after every block of runs, on one thread at a time; an
/// exception it throws stops the sweep and comes out of run_sweep. The sweep caps apply
/// (ConfigError over them) unless `allow_large`.
SweepOutput run_sweep(const SweepRequest& r,
                      const std::function<void(std::int64_t, std::int64_t)>& progress = {},
                      bool allow_large = false);

/// What a boundary search is made of, as `podia boundary` takes it (the same layers and flags
/// as a sweep: SweepRequest's members mean the same).
using BoundaryRequest = SweepRequest;

/// A boundary search resolved and checked, ready to run.
struct PreparedBoundary {
  BoundarySpec spec;
  EngineOptions opt;
};

/// Layers and checks a boundary request (ConfigError names the key on anything wrong).
PreparedBoundary prepare_boundary(const BoundaryRequest& r);

/// The tables of a finished search as text, exactly as `podia boundary` writes them, and its
/// crossings and fits as JSON (boundary.json's "crossings" and "fits").
struct BoundaryTables {
  std::string boundary_csv;  ///< [outer,] kind, estimate, interval_lo, interval_hi, bracket_lo, bracket_hi,
                             ///< probes, runs, note
  std::string probes_csv;    ///< the probes' cell statistics (cells.csv's columns)
  std::string results_csv;   ///< the probes' runs (results.csv's columns)
  nlohmann::json crossings, fits;
};
BoundaryTables boundary_tables(const BoundarySpec& spec, const BoundaryResult& result);

/// boundary.json: the resolved search, the request, where it ran, the counts, the crossings and
/// fits, and the timing (`integrate_seconds` over `integrated` runs gives the runs/s).
nlohmann::json boundary_metadata(const BoundaryRequest& r, const BoundarySpec& spec, const Backend& backend,
                                 const BoundaryResult& result, const BoundaryTables& tables,
                                 std::int64_t resumed_runs, double wall_seconds, double integrate_seconds,
                                 std::int64_t integrated);

/// A finished boundary search, in memory.
struct BoundaryOutput {
  PreparedBoundary prepared;
  BoundaryResult result;
  BoundaryTables tables;
  nlohmann::json metadata;  ///< boundary.json's content
};

/// Runs a whole boundary search in this process (no MPI ranks), without writing anything.
/// `progress(round, runs done)` is called after every block of runs (an exception it throws
/// stops the search). The grid's caps apply to the scan (ConfigError over them) unless `allow_large`.
BoundaryOutput run_boundary(const BoundaryRequest& r,
                            const std::function<void(int, std::int64_t)>& progress = {},
                            bool allow_large = false);

/// The caps of a boundary search: its coarse scan's runs (the bisection adds a few per column).
void check_boundary_caps(const BoundarySpec& spec, bool allow_large);

/// What a run is made of, as `podia simulate` takes it.
struct RunRequest {
  std::string preset;             ///< a run preset, or empty
  std::string config;             ///< a TOML file, or empty
  std::vector<std::string> sets;  ///< "key=value", applied last
};

/// Layers and checks a run request.
SimulateConfig resolve_run_request(const RunRequest& r);

/// One run and the sweep's verdict on it.
struct RunOutput {
  SimulateConfig config;
  SimulateResult result;
  analysis::RunMeasures verdict;  ///< the same run through the ensemble engine (one scalar lane)
  double wall_seconds = 0;
};

/// Integrates one resolved run and gives the sweep's verdict on it: the same engine, windows
/// and rule as a one-run sweep, so failure clause, failure time and gait are the sweep's.
/// `progress(t, t_end)`, when given, is called after every sample of the run (an exception it
/// throws stops it); the verdict's pass after it calls nothing.
RunOutput simulate_run(const SimulateConfig& sc, const std::function<void(double, double)>& progress = {});

/// run.json's "status": status, failed, failure, failure_time, gait, integrator_stop.
nlohmann::json run_status(const RunOutput& o);

}  // namespace podia::driver
