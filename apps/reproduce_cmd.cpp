#include "apps/reproduce_cmd.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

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

/// The open choices of docs/model.md, one changed at a time (docs/reproduce.md).
std::vector<Variant> sensitivity_variants() {
  return {
      {"body-9",
       "the body length D = (N - 1) d = 9 instead of N d = 10 (I = 0.04 mu D^2)",
       {"model.body_length=9.0"}},
      {"bounce-p-0.6", "the bounce rule's p threshold 0.6 instead of 0.8", {"rule.bounce_p=0.6"}},
      {"stall-0.1", "a stall below mean speed 0.1 instead of 0.05", {"rule.stall_speed=0.1"}},
      {"beta-max-0.4", "a tilt failure at |beta| > 0.4 instead of 0.5", {"rule.beta_max=0.4"}},
      {"eps-pi-25",
       "the cluster tolerance pi/25 instead of pi/50",
       {"measure.order_eps=0.12566370614359174"}},
      {"dt-0.005", "the step dt = 0.005 instead of 0.01", {"model.dt=0.005"}},
      {"starts-16", "16 initial states a phase-plane cell instead of 8", {}, 16},
      {"switch-step",
       "the push/pull switch at sin theta = 0 each step (the old rule) instead of the hysteresis band",
       {"model.switch_rule=\"step\""}},
  };
}

/// Every variant's quick study into DIR/sensitivity/NAME/, its claims measured.
double run_sensitivity(const fs::path& dir, const ReproduceArgs& a, std::vector<Variant>& variants) {
  const auto t0 = std::chrono::steady_clock::now();
  for (Variant& v : variants) {
    const auto t = std::chrono::steady_clock::now();
    std::fprintf(stderr, "podia reproduce: sensitivity %s\n", v.name.c_str());
    ReproduceArgs va = a;
    va.quick = true;
    va.movies = false;
    va.sets.insert(va.sets.end(), v.sets.begin(), v.sets.end());
    ReproduceSizes Z = reproduce_sizes(true);
    if (v.states > 0) Z.states = v.states;
    const fs::path sub = io::create_subfolders(dir, fs::path("sensitivity") / v.name);
    v.got = measure_claims(run_studies(sub, va, Z), Z);
    v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  std::string sensitivity;
  if (a.sensitivity) {
    std::vector<Variant> variants = sensitivity_variants();
    Measurements base = got;
    if (!a.quick) {  // the variants are quick studies: compare them with the quick study at the defaults
      variants.insert(variants.begin(), Variant{"defaults", "the quick study at the defaults", {}});
    }
    const double s = run_sensitivity(dir, a, variants);
    if (!a.quick) {
      base = std::move(variants.front().got);
      variants.erase(variants.begin());
    }
    sensitivity = sensitivity_section(base, variants, s);
    R.spent.push_back({"sensitivity", s});
  }
  const double wall = since(t0);
  const ReportText report = write_report(dir, a, Z, R, got, sensitivity + beyond, wall);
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
