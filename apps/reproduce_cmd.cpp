#include "apps/reproduce_cmd.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/files.hpp"
#include "apps/out_folder.hpp"
#include "apps/reproduce_beyond.hpp"
#include "apps/reproduce_claims.hpp"
#include "apps/reproduce_report.hpp"
#include "apps/reproduce_study.hpp"
#include "io/io.hpp"

namespace podia {

namespace fs = std::filesystem;

namespace {

/// The hidden file that marks a folder as podia reproduce's own.
constexpr const char* kReportMarker = ".podia-reproduce";

/// Makes `dir` ready for this report without deleting anything that is not podia's: a new or
/// empty folder is taken (and marked); a folder marked by an earlier report has its outputs
/// replaced file by file, each by the command that makes it; any other non-empty folder is
/// refused (ConfigError), since it holds someone's own files.
void claim_report_folder(const fs::path& dir) {
  std::error_code ec;
  const bool ours = fs::exists(dir / kReportMarker, ec);
  bool empty = true;  // but for our own lock
  for (const auto& e : fs::directory_iterator(dir, ec)) empty = empty && e.path().filename() == ".podia.lock";
  if (!ours && !empty)
    throw ConfigError("--out '" + dir.string() +
                      "': is not empty and was not made by podia reproduce; "
                      "give a new or empty folder (podia never deletes a folder's contents)");
  if (!ours)
    io::write_atomic(dir / kReportMarker,
                     "podia reproduce writes here; its outputs are replaced by the next run\n");
}

}  // namespace

ReproduceSizes reproduce_sizes(bool quick) {
  ReproduceSizes s;
  if (quick) {
    s.level = 0.99;
    s.starts = 64;
    s.mc_runs = 20;
    s.states = 8;
    s.replicates = 400;
    s.mg_steps = 6;     // 0.5 apart: a subset of the full grid's 0.125
    s.fmax_steps = 7;   // 0.5 apart: a subset of the full grid's 0.1
    s.gamma_steps = 4;  // 30 apart: a subset of the full grid's 5
  }
  return s;
}

int run_reproduce(const ReproduceArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const fs::path dir(a.out);
  check_out(a.out);
  if (a.threads < 0) throw ConfigError("--threads: must be >= 1");
  const auto lock = claim_out(dir);  // one podia per folder; the runs and sweeps lock their own
  claim_report_folder(dir);
  const ReproduceSizes Z = reproduce_sizes(a.quick);
  StudyResults R = run_studies(dir, a, Z);
  auto stage = std::chrono::steady_clock::now();
  const Measurements got = measure_claims(R, Z);
  R.spent.push_back({"statistics", since(stage)});
  stage = std::chrono::steady_clock::now();
  const std::string beyond = reproduce_beyond(dir, a.quick, a.threads, Z.level);  // podia's own studies
  R.spent.push_back({"beyond the paper's sweeps", since(stage)});
  const double wall = since(t0);
  const ReportText report = write_report(dir, a, Z, R, got, beyond, wall);
  OutputSet files{dir};
  files.open("REPORT.md") << report.markdown;
  files.commit();
  const auto& c = report.paper;
  std::printf(
      "podia reproduce: of %d paper claims %d agree, %d differ, %d inconclusive, %d not run (%.1f s) -> %s\n",
      c[0] + c[1] + c[2] + c[3], c[0], c[1], c[2], c[3], wall, (dir / "REPORT.md").c_str());
  return 0;
}

}  // namespace podia
