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

namespace podia::driver {

/// What a sweep is made of, as `podia sweep` takes it: the layers (preset < config < sets) and
/// where to run it. None of threads, chunk, isa and backend changes a result.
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
/// exception it throws stops the sweep and comes out of run_sweep.
SweepOutput run_sweep(const SweepRequest& r,
                      const std::function<void(std::int64_t, std::int64_t)>& progress = {});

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
RunOutput simulate_run(const SimulateConfig& sc);

/// run.json's "status": status, failed, failure, failure_time, gait, integrator_stop.
nlohmann::json run_status(const RunOutput& o);

}  // namespace podia::driver
