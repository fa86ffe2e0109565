#pragma once
/// Where a sweep's runs are integrated, behind one interface: `cpu` (TBB threads and SIMD
/// lanes), `mpi` (the cpu engine on every rank of an MPI job, rank 0 collecting), `cuda` (one
/// GPU thread a run). `make_backend` is the one place that decides; the commands only call
/// `run` and record `describe()`.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "analysis/run_measures.hpp"
#include "ensemble/distributed.hpp"
#include "ensemble/engine.hpp"

namespace podia {

class Backend {
 public:
  using Make = std::function<RunInput(std::int64_t)>;
  using Done = std::function<void(std::int64_t first, std::span<const analysis::RunMeasures>)>;
  virtual ~Backend() = default;
  /// Integrates runs [first, first + count) with run_ensemble's contract: `done` gets blocks
  /// of consecutive runs in run order (on rank 0 only, for mpi). Call it on every rank.
  virtual void run(std::int64_t first, std::int64_t count, const Make& make, const Done& done) = 0;
  /// What sweep.json records about where the runs ran: backend, isa, lanes, threads, chunk,
  /// ranks (mpi), device (cuda). None of it changes a result.
  virtual nlohmann::json describe() const = 0;
  /// One short phrase for the summary line, e.g. "avx512 x8 lanes, 2 threads" or "cuda".
  virtual std::string summary() const = 0;
};

/// The backend for `--backend which` (cpu, cuda or auto) in this job: several MPI ranks make
/// `mpi`; `auto` takes cuda where a usable GPU is present and the precision is double.
/// Throws ConfigError (exit 2) for a backend this build or machine cannot give. `groups`: the
/// sweep's engine groups (SweepConfig::groups); the GPU runs one, so `auto` keeps a grouped
/// sweep on the CPU and `cuda` refuses it.
std::unique_ptr<Backend> make_backend(const std::string& which, const EngineConfig& cfg,
                                      const EngineOptions& opt, const Distributed& world,
                                      std::int64_t groups = 1);

}  // namespace podia
