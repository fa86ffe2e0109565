#include "apps/out_folder.hpp"

#include <cmath>
#include <cstdio>

#include "config/run_config.hpp"  // ConfigError

namespace podia {

namespace fs = std::filesystem;

void check_out(const std::string& dir) {
  if (dir.empty()) throw ConfigError("--out: must name a folder");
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

namespace {
std::string human_bytes(double b) {
  const char* unit[] = {"B", "KB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (b >= 1000 && u < 5) {
    b /= 1000;
    ++u;
  }
  char s[32];
  std::snprintf(s, sizeof s, "%.3g %s", b, unit[u]);
  return s;
}
std::string sci(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", v);
  return s;
}
std::string human_time(double seconds) {
  char s[48];
  if (seconds < 120)
    std::snprintf(s, sizeof s, "%.3g s", seconds);
  else if (seconds < 7200)
    std::snprintf(s, sizeof s, "%.3g min", seconds / 60);
  else if (seconds < 2 * 86400)
    std::snprintf(s, sizeof s, "%.3g h", seconds / 3600);
  else
    std::snprintf(s, sizeof s, "%.3g days", seconds / 86400);
  return s;
}
}  // namespace

std::string describe(const Estimate& e) {
  return sci(e.run_steps) + " integrator steps (about " + human_time(e.run_steps / kRunStepsPerCoreSecond) +
         " on one core) and " + human_bytes(e.bytes) + " of memory";
}

void check_estimate(const std::string& what, const Estimate& e, double max_steps, double max_bytes,
                    bool allow_large) {
  if (allow_large) return;
  const bool steps_over = !(e.run_steps <= max_steps), bytes_over = !(e.bytes <= max_bytes);  // NaN is over
  if (!steps_over && !bytes_over) return;
  throw ConfigError(what + ": estimated " + describe(e) + ", over the cap of " + sci(max_steps) +
                    " steps and " + human_bytes(max_bytes) + "; pass --allow-large to run it anyway");
}

}  // namespace podia
