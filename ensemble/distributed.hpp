#pragma once
/// An ensemble spread over MPI ranks (`mpirun -np K podia sweep ...`, `srun podia sweep ...`).
///
/// Rank 0 is the master and a worker at once: its main thread hands out blocks of consecutive
/// runs on demand with point-to-point messages (a rank asks for the next block by returning the
/// last one), puts the returned blocks back in run order and calls `done`; a helper thread on
/// rank 0 integrates blocks from the same queue with rank 0's own TBB threads. Every other rank
/// integrates the blocks it is given, with its own TBB threads and SIMD lanes, and writes
/// nothing. Runs are pure functions of (config, run), so where a run is integrated never
/// changes its result; measures travel as raw doubles and ints, so rank 0 sees the same bits.
///
/// Without MPI (a build without it, or a process not started by an MPI launcher) everything
/// here falls back to one process: `run_distributed` is `run_ensemble`.
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "analysis/run_measures.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/sweep.hpp"

namespace podia {

/// This process's place in the job.
struct Distributed {
  int rank = 0;  ///< 0 writes the outputs
  int size = 1;  ///< ranks in the job; 1 without MPI
  bool root() const { return rank == 0; }
  /// Whether this build has MPI compiled in.
  static bool enabled();
  /// The world as seen after `mpi_init` ({0, 1} before it, or without MPI).
  static Distributed world();
};

/// Starts MPI if this process was started by an MPI launcher (mpirun/mpiexec, or srun with a
/// PMI plugin), else does nothing: a plain `podia` never pays MPI's start-up (about 1 s for an
/// Open MPI singleton). Set PODIA_MPI=0 to never start it, PODIA_MPI=1 to always. Returns
/// whether MPI is running. Throws std::runtime_error when a launcher started several tasks
/// that cannot see each other (srun without a PMI plugin, or a build without MPI), since each
/// would then write the whole sweep.
bool mpi_init(int* argc, char*** argv);

/// Ends MPI and returns `rc` for main to return. A nonzero `rc` in a job of several ranks
/// aborts the whole job (MPI_Abort), so a rank that failed never leaves the others waiting.
int mpi_finalize(int rc);

/// Integrates runs [first, first + count) across every rank of the job; call it on all
/// ranks. Rank 0's `first` and `count` decide the work (a resumed sweep passes the runs still
/// to do); other ranks' are ignored. `make(run)` is called on whichever rank integrates `run`.
/// `done(first, block)` is called on rank 0 only, from the calling thread, for consecutive
/// blocks in run order, so whatever it writes is always a prefix of the runs. Call it from
/// the thread that called `mpi_init` (MPI_THREAD_FUNNELED). With one rank this is `run_ensemble`.
void run_distributed(
    const EngineConfig& cfg, const EngineOptions& opt, std::int64_t first, std::int64_t count,
    const std::function<RunInput(std::int64_t)>& make,
    const std::function<void(std::int64_t first, std::span<const analysis::RunMeasures>)>& done);

/// Rows already in the checkpoint before the runs of the next `run_distributed` (a boundary
/// search numbers each round's runs from 0, after the earlier rounds' rows), so a stopped
/// rank 0 counts every saved run when it says how many --resume will keep. 0 by default.
void note_saved_before(std::int64_t rows);

/// Every rank parses the sweep itself; this checks they parsed the same one before anything
/// is written. Collective (call it on all ranks); rank 0 throws std::runtime_error naming a
/// rank whose `key` differs from its own. Does nothing with one rank.
void check_same_everywhere(std::uint64_t key);

/// An MPI job's rounds (a boundary search's, study/boundary.hpp): rank 0's list of runs,
/// copied to every rank (collective; call it on all ranks; nothing with one rank). The other
/// ranks integrate each round's runs through the same Backend call; an empty list ends the search.
void broadcast_runs(std::vector<std::int64_t>& runs);

/// FNV-1a of a text: the same on every rank and build.
std::uint64_t fingerprint(std::string_view text);
/// A `key` for `check_same_everywhere`: the sweep as resolved (initial states from a file
/// included) and the precision, everything a run's result depends on.
std::uint64_t sweep_key(const SweepSpec& spec, Precision precision);

}  // namespace podia
