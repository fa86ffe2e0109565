#pragma once
#include <string>
#include <vector>

namespace podia {

struct BoundaryArgs {
  std::string config, preset, out, isa = "auto", precision = "double";
  std::string backend = "cpu";  ///< cpu, cuda, or auto
  std::string over;  ///< a podia sweep folder of the same plane: boundary.png draws over its phase map
  std::vector<std::string> sets;
  int threads = 0;  ///< 0: every core
  int chunk = 64;
  bool resume = false, quiet = false, images = true, dry_run = false;
  bool allow_large = false;  ///< lift the caps on estimated work and memory
};

/// `podia boundary`: finds the boundaries (study/boundary.hpp) and writes boundary.csv,
/// results.csv (the probes' runs, as a sweep's rows), probes.csv (their cell statistics),
/// boundary.json (+ boundary.png). The same layering, presets, checkpoint, --resume, lock and
/// exit codes as `podia sweep`. With `out`, the search's crossings and fits are handed back too
/// (podia reproduce reads them typed, not from the files).
struct BoundaryResult;
int run_boundary(const BoundaryArgs& a, BoundaryResult* out = nullptr);

/// The hidden file in a boundary folder that records what the search is (`--resume` compares it).
inline constexpr const char* kBoundaryIdentityFile = ".podia-boundary.json";

}  // namespace podia
