#include "apps/reproduce_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "apps/boundary_cmd.hpp"
#include "apps/out_folder.hpp"
#include "apps/report_text.hpp"
#include "apps/simulate_cmd.hpp"
#include "io/io.hpp"
#include "kernels/random.hpp"

namespace podia {
namespace {

namespace fs = std::filesystem;

using report::num;

std::string range(double from, double to, int steps) {
  return "{from=" + num(from, 6) + ",to=" + num(to, 6) + ",steps=" + std::to_string(steps) + "}";
}
std::vector<std::string> plane(const std::string& a1, const std::string& r1, const std::string& a2,
                               const std::string& r2, int states) {
  return {"sweep." + a1 + "=" + r1, "sweep." + a2 + "=" + r2,
          "sweep.initial_states=" + std::to_string(states)};
}
std::vector<std::string> noise_runs(const ReproduceSizes& Z) {
  return {"perturb.runs=" + std::to_string(Z.mc_runs)};
}
std::vector<std::string> noise_runs_bounce(const ReproduceSizes& Z) {
  auto s = noise_runs(Z);
  s.push_back("model.fmax=1.35");
  return s;
}
std::vector<std::string> substrate(const char* wave_length) {
  return {"sweep.mg=[1.5]",
          "sweep.fmax=[1.35]",
          "model.terrain=\"wavy\"",
          std::string("model.wave_length=") + wave_length,
          "sweep.wave_amplitude=[0.01, 0.02, 0.03, 0.04, 0.05, 0.2, 0.25, 0.3]",
          "sweep.initial_states=1"};
}

/// The report's progress line and its stage clock.
struct StageClock {
  std::vector<std::pair<std::string, double>>& spent;
  std::chrono::steady_clock::time_point stage = std::chrono::steady_clock::now();
  void say(const std::string& what) const { std::fprintf(stderr, "podia reproduce: %s\n", what.c_str()); }
  void lap(const std::string& what) {
    const auto now = std::chrono::steady_clock::now();
    spent.push_back({what, std::chrono::duration<double>(now - stage).count()});
    stage = now;
  }
};

/// What `podia sweep` wrote into `dir` before (a report run again into its own folder):
/// those files only, so the sweep can run afresh; a user's own files stay.
void clear_sweep_outputs(const fs::path& dir) {
  for (const char* f : {"results.csv", "cells.csv", "sweep.json", ".results.csv.partial", kSweepIdentityFile})
    io::remove_file(dir / f);
  for (const char* f : kSweepImages) io::remove_file(dir / f);
}

/// What `podia boundary` wrote into `dir` before: those files only.
void clear_boundary_outputs(const fs::path& dir) {
  for (const char* f : {"results.csv", "boundary.csv", "probes.csv", "boundary.json", "boundary.png",
                        ".results.csv.partial", kBoundaryIdentityFile})
    io::remove_file(dir / f);
}

void run_singles(const fs::path& dir, const ReproduceArgs& a, StudyResults& R, StageClock& clock) {
  for (const RunStudy& r : run_studies_list()) {
    const std::string name = r.name();
    clock.say("run " + name);
    SimulateArgs s;
    s.preset = std::string(r.preset);
    s.out = io::create_subfolders(dir, fs::path("runs") / name).string();  // a link there is refused
    s.movie = a.movies && !a.quick && !r.movie.empty();
    for (std::string_view set : r.sets) s.sets.emplace_back(set);
    s.sets.insert(s.sets.end(), a.sets.begin(), a.sets.end());
    s.quiet = true;
    s.units = a.units;
    run_simulate(s, &R.runs[name]);  // replaces an earlier run's files in that folder, nothing else
  }
  clock.lap(a.movies && !a.quick ? "single runs and their movies" : "single runs");
  clock.say("stand");
  StandArgs s;
  s.out = io::create_subfolders(dir, "runs/stand").string();
  s.quiet = true;
  run_stand(s, &R.stand);
  clock.lap("the standing foot");
}

void run_sweep_study(const fs::path& dir, const ReproduceArgs& a, const ReproduceSizes& Z,
                     const SweepStudy& st, StudyResults& R, StageClock& clock) {
  const std::string folder(st.folder);
  clock.say("sweep " + folder);
  SweepArgs s;
  s.preset = std::string(st.preset);
  s.sets = st.sets(Z);
  s.sets.insert(s.sets.end(), a.sets.begin(), a.sets.end());
  s.out = io::create_subfolders(dir, folder).string();
  s.quiet = true;
  s.threads = a.threads;
  clear_sweep_outputs(s.out);
  SweepOutcome& o = R.sweeps[folder];
  run_sweep(s, &o);
  clock.lap("sweep " + folder + " (" + std::to_string(o.runs.size()) + " runs)");
}

/// The (mg, F_max) plane's limits found directly (podia boundary, preset boundary-mg-fmax),
/// into DIR/FOLDER, drawn over DIR/OVER's phase map. Quick: 9 mg columns, resolution 0.05,
/// 8 starts a probe (the full: the preset, 100 columns to 0.01, 16 starts); `single`: the
/// paper's one start a probe.
void run_boundary_study(const fs::path& dir, const ReproduceArgs& a, const std::string& folder,
                        const std::string& over, bool single, BoundaryResult& out, StageClock& clock) {
  clock.say("boundary " + folder);
  BoundaryArgs b;
  b.preset = "boundary-mg-fmax";
  if (a.quick)
    b.sets = {"sweep.mg={from=0.5,to=3.0,steps=9}", "sweep.initial_states=8", "boundary.resolution=0.05"};
  if (single) b.sets.push_back("sweep.initial_states=1");
  b.sets.insert(b.sets.end(), a.sets.begin(), a.sets.end());
  b.out = io::create_subfolders(dir, folder).string();
  b.over = (dir / over).string();  // boundary.png over that plane's phase map
  b.quiet = true;
  b.threads = a.threads;
  clear_boundary_outputs(b.out);
  run_boundary(b, &out);
  clock.lap("boundary " + folder + " (" + std::to_string(out.runs) + " runs)");
}

std::string exact_list(const std::vector<double>& v) {
  std::string o = "[";
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + report::exact(v[i]);
  return o + "]";
}

/// The first run at noise 0.1 of a bounce-robustness sweep, and the `--set` that rebuilds its
/// start from the sweep's own draws (ensemble/sweep.cpp: the base start plus level x the run's
/// normal draw). {runs.size(), {}} when the sweep has no run at 0.1.
std::pair<std::size_t, std::vector<std::string>> noisy_run(const SweepOutcome& o,
                                                           const driver::RunOutput& bounce, bool ic) {
  const std::size_t K = o.cells.empty() ? 0 : o.runs.size() / o.cells.size();
  std::size_t r = o.runs.size();
  for (std::size_t k = 0; k < o.runs.size(); ++k)
    if (std::abs(o.axes[0].values[k / K] - 0.1) < 1e-9) {
      r = k;
      break;
    }
  if (r == o.runs.size()) return {r, {}};
  const std::vector<double>& base = bounce.result.theta0;
  const RunConfig& cfg = bounce.config.run;  // the sweeps' base: the crawl at F_max 1.35
  std::vector<double> v;
  if (ic) {
    const double theta_max = std::numbers::pi / 3, lim = std::numbers::pi / 2 - 0.05;
    for (std::size_t n = 0; n < base.size(); ++n)
      v.push_back(std::clamp(
          base[n] + 0.1 * theta_max * random::normal(cfg.seed, std::uint64_t(r), random::theta_noise, n),
          -lim, lim));
    return {r, {"theta0=" + exact_list(v)}};
  }
  for (std::size_t n = 0; n < cfg.fmax.size(); ++n)  // the sweep's loop (ensemble/sweep.cpp)
    v.push_back(std::max(
        0.0, cfg.fmax[n] * (1.0 + 0.1 * random::normal(cfg.seed, std::uint64_t(r), random::fmax_noise, n))));
  return {r, {"fmax=" + exact_list(v)}};
}

/// Movies S6-S9 (full study only): one representative run of each bounce-robustness study.
/// The noisy starts are the first run at noise 0.1 of robust-ic-bounce / robust-fmax-bounce;
/// the substrates are the bounce start on y = a sin(2 pi x) with a = 0.03 (weak) and 0.25
/// (strong), cells of substrate-bounce-fine.
void run_robust_movies(const fs::path& dir, StudyResults& R, StageClock& clock) {
  clock.say("movies S6-S9");
  struct Plan {
    std::string paper, folder, what;
    std::vector<std::string> sets;
    const SweepOutcome* from = nullptr;
    std::size_t run = 0;
  };
  std::vector<Plan> plans;
  const SweepOutcome &bic = R.sweep("robust-ic-bounce"), &bfm = R.sweep("robust-fmax-bounce");
  {
    auto [r, sets] = noisy_run(bic, R.run("bounce"), true);
    plans.push_back({"S6", "bounce-ic-noise",
                     "the bounce start, initial angles perturbed (std 0.1 theta_max)", sets, &bic, r});
  }
  {
    auto [r, sets] = noisy_run(bfm, R.run("bounce"), false);
    plans.push_back(
        {"S7", "bounce-fmax-noise", "the bounce start, per-foot F_max perturbed (std 0.1)", sets, &bfm, r});
  }
  plans.push_back({"S8",
                   "bounce-wavy-weak",
                   "the bounce start on y = 0.03 sin(2 pi x) (weak substrate)",
                   {"terrain=\"wavy\"", "wave_length=1.0", "wave_amplitude=0.03"}});
  plans.push_back({"S9",
                   "bounce-wavy-strong",
                   "the bounce start on y = 0.25 sin(2 pi x) (strong substrate)",
                   {"terrain=\"wavy\"", "wave_length=1.0", "wave_amplitude=0.25"}});
  for (const Plan& p : plans) {
    if (p.sets.empty()) continue;  // no run at noise 0.1 in this study
    SimulateArgs sa;
    sa.preset = "bounce";
    sa.sets = p.sets;
    sa.out = io::create_subfolders(dir, fs::path("runs") / p.folder).string();
    sa.movie = true;
    sa.quiet = true;
    driver::RunOutput out;
    run_simulate(sa, &out);
    std::string what = p.what + ": " + std::string(analysis::to_string(out.verdict.gait)) +
                       ", x-displacement " + num(out.verdict.x_displacement, 6);
    if (p.from)
      what += " (run " + std::to_string(p.run) +
              " of the sweep: " + std::string(analysis::to_string(p.from->runs[p.run].gait)) + ", " +
              num(p.from->runs[p.run].x_displacement, 6) + ")";
    R.robust_movies.push_back({p.paper, p.folder, what});
  }
  clock.lap("movies S6-S9");
}

}  // namespace

const std::vector<RunStudy>& run_studies_list() {
  static const std::vector<RunStudy> list = {
      {"walker2", "S1"},     {"crawl", "S2"},
      {"bounce", "S3"},      {"wavy-fine", "S4"},
      {"wavy-long", ""},     {"stairs-wide", "S5"},
      {"stairs-narrow", ""}, {"stairs-narrow", "", "stairs-narrow-h0.25", {"stair_height=0.25"}}};
  return list;
}

const std::vector<SweepStudy>& sweep_studies() {
  static const std::vector<SweepStudy> list = {
      // random starts at F_max = 1 and 1.35 (how typical the paper's start is; crawl and bounce at one F_max)
      {"starts", "phase-mg-fmax",
       [](const ReproduceSizes& Z) -> std::vector<std::string> {
         return {"sweep.mg=[1.5]", "sweep.fmax=[1.0, 1.35]",
                 "sweep.initial_states=" + std::to_string(Z.starts)};
       }},
      // robustness: the crawl start (Figs. 6-7) and the bounce start (S6-S9)
      {"robust-ic", "robust-ic", noise_runs},
      {"robust-fmax", "robust-fmax", noise_runs},
      {"robust-ic-bounce", "robust-ic", noise_runs_bounce},
      {"robust-fmax-bounce", "robust-fmax", noise_runs_bounce},
      // the bounce start on wavy substrates of rising amplitude (S6-S9): deterministic runs
      {"substrate-bounce-fine", "phase-mg-fmax", [](const ReproduceSizes&) { return substrate("1.0"); }},
      {"substrate-bounce-long", "phase-mg-fmax", [](const ReproduceSizes&) { return substrate("5.0"); }},
      // the phase planes (Fig. 10): random starts, and the paper's protocol (its one start in every cell)
      {"phase-mg-fmax", "phase-mg-fmax",
       [](const ReproduceSizes& Z) {
         return plane("mg", range(0.5, 3.0, Z.mg_steps), "fmax", range(0.2, 3.2, Z.fmax_steps), Z.states);
       },
       true},
      {"phase-gamma-fmax", "phase-gamma-fmax",
       [](const ReproduceSizes& Z) {
         return plane("gamma", range(10, 100, Z.gamma_steps), "fmax", range(0.2, 3.2, Z.fmax_steps),
                      Z.states);
       },
       true},
      {"phase-gamma-mg", "phase-gamma-mg",
       [](const ReproduceSizes& Z) {
         return plane("gamma", range(10, 100, Z.gamma_steps), "mg", range(0.5, 3.0, Z.mg_steps), Z.states);
       },
       true},
      {"phase-mg-fmax-paper", "phase-mg-fmax",
       [](const ReproduceSizes& Z) {
         return plane("mg", range(0.5, 3.0, Z.mg_steps), "fmax", range(0.2, 3.2, Z.fmax_steps), 1);
       },
       true},
      {"phase-gamma-fmax-paper", "phase-gamma-fmax",
       [](const ReproduceSizes& Z) {
         return plane("gamma", range(10, 100, Z.gamma_steps), "fmax", range(0.2, 3.2, Z.fmax_steps), 1);
       },
       true},
      {"phase-gamma-mg-paper", "phase-gamma-mg",
       [](const ReproduceSizes& Z) {
         return plane("gamma", range(10, 100, Z.gamma_steps), "mg", range(0.5, 3.0, Z.mg_steps), 1);
       },
       true},
  };
  return list;
}

StudyResults run_studies(const fs::path& dir, const ReproduceArgs& a, const ReproduceSizes& Z) {
  StudyResults R;
  StageClock clock{R.spent};
  run_singles(dir, a, R, clock);
  for (const SweepStudy& st : sweep_studies()) run_sweep_study(dir, a, Z, st, R, clock);
  run_boundary_study(dir, a, "boundary-mg-fmax", "phase-mg-fmax", false, R.boundary, clock);
  run_boundary_study(dir, a, "boundary-mg-fmax-paper", "phase-mg-fmax-paper", true, R.boundary_paper, clock);
  if (a.movies && !a.quick) run_robust_movies(dir, R, clock);
  return R;
}

}  // namespace podia
