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
inline constexpr const char* kSweepImages[] = {"phase_p.png",    "phase_bounce.png",    "phase_gait.png",
                                               "phase_fail.png", "cost_locomotion.png", "cost_transport.png",
                                               "sweep_1d.png",   "robustness.png"};

/// The work caps (Estimate, check_estimate) live with the driver (api/driver.hpp): the library
/// applies them too.

}  // namespace podia
