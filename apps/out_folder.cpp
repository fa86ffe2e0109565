#include "apps/out_folder.hpp"

#include <cmath>
#include <cstdio>

#include "config/run_config.hpp"  // ConfigError

namespace podia {

namespace fs = std::filesystem;

void check_out(const std::string& dir) {
  if (dir.empty()) throw ConfigError("--out: required (the folder to write into)");
  const std::string why = io::out_problem(dir);
  if (!why.empty()) throw ConfigError("--out '" + dir + "': " + why);
}

std::unique_ptr<io::FolderLock> claim_out(const fs::path& dir) {
  io::create_folders(dir);
  auto lock = std::make_unique<io::FolderLock>(dir);
  if (!lock->locked())
    throw ConfigError("--out '" + dir.string() + "': another podia is writing into this folder (it holds " +
                      (dir / ".podia.lock").string() + "); wait for it, or use another folder");
  io::remove_stale_temporaries(dir);
  return lock;
}

bool holds_run(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "trajectory.csv", ec) || fs::exists(dir / "run.json", ec);
}

bool holds_sweep(const fs::path& dir) {
  std::error_code ec;
  for (const char* f : {"results.csv", ".results.csv.partial", ".podia-sweep.json"})
    if (fs::exists(dir / f, ec)) return true;
  return false;
}

}  // namespace podia
