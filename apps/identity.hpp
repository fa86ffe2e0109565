#pragma once
/// The identity of a sweep or a boundary search, kept beside its checkpoint
/// (`.podia-sweep.json`, `.podia-boundary.json`): everything that can change a result, so
/// `--resume` reuses a run only for the same work. Threads, chunk, ISA, ranks, backend, quiet
/// and images are left out: results are bit-identical across them (the tests check it).
/// Input files are recorded by content (FNV-1a 64 of their bytes, io::fnv1a64), not by path.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "config/sweep_config.hpp"

namespace podia {

/// {"podia_version", "precision", `wrapper`: `spec_json` without input paths, "initial_states"
/// (the states a file gave), "inputs": grid.inputs}. `wrapper` is "sweep" or "boundary".
nlohmann::json work_identity(const std::string& wrapper, nlohmann::json spec_json, const SweepConfig& grid,
                             const std::string& precision);

/// Reads an identity file (io::read_input: a read error is an io::IoError); one that is not
/// JSON is a ConfigError saying `what` cannot be checked.
nlohmann::json read_identity(const std::filesystem::path& p, const std::string& what);

/// Why `was` (the folder's identity) and `now` are different work, in one line: the first key
/// that differs with both values ("model.t_end: was 4, now 5"), else the first input file whose
/// content changed ("model.profile_file 'g.csv': its content changed ..."); empty when they
/// are the same.
std::string identity_difference(const nlohmann::json& was, const nlohmann::json& now);

}  // namespace podia
