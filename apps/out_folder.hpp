#pragma once
/// What `--out DIR` may be, for every command: checked before any work, locked while a
/// command writes, and never deleted. A folder holds one kind of output: a run (`podia
/// simulate`), a sweep (`podia sweep`) or a report (`podia reproduce`, which makes the other
/// two inside it).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "io/io.hpp"

namespace podia {

/// Throws ConfigError (exit 2) naming `--out` when DIR exists and is not a folder, or when it
/// cannot be created or written. Call first, before reading any config.
void check_out(const std::string& dir);

/// Creates DIR, takes its lock (ConfigError when another podia holds it) and removes the
/// temporaries a killed podia left in it.
std::unique_ptr<io::FolderLock> claim_out(const std::filesystem::path& dir);

/// What an existing folder holds.
bool holds_run(const std::filesystem::path& dir);    ///< trajectory.csv or run.json
bool holds_sweep(const std::filesystem::path& dir);  ///< results.csv, its checkpoint or identity

/// The files a run folder holds (tables, figure, movie): what a new run replaces.
inline constexpr const char* kRunFiles[] = {"trajectory.csv", "events.csv", "run.json",
                                            "run.png",        "run.mp4",    "run.avi"};
/// The images a sweep folder may hold.
inline constexpr const char* kSweepImages[] = {"phase_p.png",         "phase_bounce.png",
                                               "cost_locomotion.png", "cost_transport.png",
                                               "sweep_1d.png",        "robustness.png"};

/// The work a command is about to do, estimated before it starts; refused over a cap.
struct Estimate {
  double run_steps = 0;  ///< integrator steps over every run
  double bytes = 0;      ///< memory the command keeps (samples, results)
};
/// "5.6e+07 integrator steps (about 5.6 s on one core) and 191 KB of memory".
std::string describe(const Estimate& e);
/// Throws ConfigError naming the estimate and `--allow-large` when it is over the caps:
/// `max_steps` steps or `max_bytes` bytes. `what` says what is estimated ("sweep of 36 runs").
void check_estimate(const std::string& what, const Estimate& e, double max_steps, double max_bytes,
                    bool allow_large);

/// Integrator steps a core does in a second, for the time estimate (AVX-512 double on this
/// project's 2-core machine, BENCHMARKS.md: about 1e7; a slower machine takes longer).
inline constexpr double kRunStepsPerCoreSecond = 1e7;

}  // namespace podia
