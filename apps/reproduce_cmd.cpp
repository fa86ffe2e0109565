#include "apps/reproduce_cmd.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/rule.hpp"
#include "apps/files.hpp"
#include "apps/out_folder.hpp"
#include "apps/simulate_cmd.hpp"
#include "apps/sweep_cmd.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/sweep.hpp"
#include "io/io.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {
namespace {

namespace fs = std::filesystem;
using analysis::Gait;
using analysis::RunMeasures;

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

/// One claim of the paper (or of MODEL.md §5) and what podia measured.
struct Claim {
  std::string figure, claim, measured;
  bool agrees;
};

/// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n,
               my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0 ? sxy / sxx : NAN;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  if (n < 3) return NAN;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n,
               my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

std::string join(const std::vector<double>& v, int digits = 2) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + num(x, digits);
  return s;
}

}  // namespace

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

/// What `podia sweep` wrote into `dir` before (a report run again into its own folder):
/// those files only, so the sweep can run afresh; a user's own files stay.
void clear_sweep_outputs(const fs::path& dir) {
  for (const char* f : {"results.csv", "cells.csv", "sweep.json", ".results.csv.partial", kSweepIdentityFile})
    io::remove_file(dir / f);
  for (const char* f : kSweepImages) io::remove_file(dir / f);
}

int run_reproduce(const ReproduceArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir(a.out);
  check_out(a.out);
  if (a.threads < 0) throw ConfigError("--threads: must be >= 1");
  const auto lock = claim_out(dir);  // one podia per folder; the runs and sweeps lock their own
  claim_report_folder(dir);
  std::vector<Claim> claims;
  std::ostringstream md;
  auto say = [&](const std::string& what) { std::fprintf(stderr, "podia reproduce: %s\n", what.c_str()); };

  // ---- single runs: figures (and movies in the full study) -----------------------------
  const std::vector<std::string> runs = {"walker2",   "crawl",       "bounce",       "wavy-fine",
                                         "wavy-long", "stairs-wide", "stairs-narrow"};
  std::map<std::string, driver::RunOutput> ran;  // each run's outcome, typed (never read back from its files)
  for (const auto& r : runs) {
    say("run " + r);
    SimulateArgs s;
    s.preset = r;
    s.out = (dir / "runs" / r).string();
    s.movie = !a.quick &&
              (r == "walker2" || r == "crawl" || r == "bounce" || r == "wavy-fine" || r == "stairs-wide");
    s.quiet = true;
    run_simulate(s, &ran[r]);  // replaces an earlier run's files in that folder, nothing else
  }
  auto measure_run = [&](const std::string& r) { return ran.at(r).verdict; };
  // walker: speed and stride period
  {
    const SimulateResult& w_run = ran.at("walker2").result;
    const double x = w_run.final.body.x, t = w_run.final.t;
    std::vector<double> detach0;
    for (const EventRecord& e : w_run.events)
      if (e.foot == 0 && e.kind == EventKind::detach && e.t > t / 2) detach0.push_back(e.t);
    const double stride =
        detach0.size() > 1 ? (detach0.back() - detach0.front()) / double(detach0.size() - 1) : NAN;
    const RunMeasures w = measure_run("walker2");
    claims.push_back({"two-foot walker",
                      "walks forward in anti-phase, about 0.68 length units a time unit (MODEL §5)",
                      "mean speed " + num(x / t) + " (x(" + num(t) + ") = " + num(x, 4) + ")",
                      std::abs(x / t - 0.68) < 0.07 && w.failure == analysis::Failure::none});
    claims.push_back({"two-foot walker", "stride period about 3.3 (MODEL §5)", "stride period " + num(stride),
                      std::abs(stride - 3.3) < 0.35});
  }
  const RunMeasures crawl = measure_run("crawl"), bounce = measure_run("bounce");
  claims.push_back(
      {"crawl (Fig. 4 left)", "order parameter about 0.3; forward motion, small oscillation",
       "p = " + num(crawl.mean_p) + ", speed " + num(crawl.mean_speed) + ", std y " + num(crawl.y_std),
       crawl.gait == Gait::crawl && crawl.mean_p > 0.2 && crawl.mean_p < 0.45});
  claims.push_back({"bounce (Fig. 4 right)", "order parameter near 1, two anti-phase clusters",
                    "p = " + num(bounce.mean_p) + ", gait " + std::string(analysis::to_string(bounce.gait)),
                    bounce.gait == Gait::bounce && bounce.mean_p > 0.95});
  claims.push_back({"crawl vs bounce (Fig. 5a)", "bounce: a dominant frequency in y, large amplitude",
                    "peak share " + num(crawl.peak_share) + " -> " + num(bounce.peak_share) + " at f = " +
                        num(bounce.frequency) + "; std y " + num(crawl.y_std) + " -> " + num(bounce.y_std),
                    bounce.peak_share > crawl.peak_share && bounce.y_std > crawl.y_std});
  const double shorter = 1 - bounce.mean_stroke / crawl.mean_stroke;
  claims.push_back({"power stroke", "about 35% shorter in the bounce than in the crawl",
                    num(100 * shorter, 2) + "% shorter (" + num(crawl.mean_stroke) + " -> " +
                        num(bounce.mean_stroke) + ")",
                    shorter > 0.2 && shorter < 0.5});
  {
    std::string speeds;
    bool all_crawl = true, slower = true;
    for (const char* t : {"wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow"}) {
      const RunMeasures m = measure_run(t);
      const double ratio = m.mean_speed / crawl.mean_speed;
      speeds += std::string(speeds.empty() ? "" : "; ") + t + " " + std::string(analysis::to_string(m.gait)) +
                ", " + num(100 * (1 - ratio), 2) + "% slower";
      all_crawl = all_crawl && m.failure == analysis::Failure::none;
      slower = slower && ratio < 1.0;
    }
    claims.push_back({"terrain (Fig. 6)",
                      "crawls on wavy terrain and stairs without retuning (10-20% slower, MODEL §5)", speeds,
                      all_crawl && slower});
  }

  // ---- sweeps -----------------------------------------------------------------------------
  auto sweep = [&](const std::string& preset, std::vector<std::string> sets) {
    say("sweep " + preset);
    SweepArgs s;
    s.preset = preset;
    s.sets = std::move(sets);
    s.out = (dir / preset).string();
    s.quiet = true;
    s.threads = a.threads;
    clear_sweep_outputs(s.out);
    SweepOutcome o;
    run_sweep(s, &o);
    return o;
  };
  const std::vector<std::string> mc =
      a.quick ? std::vector<std::string>{"perturb.runs=8"} : std::vector<std::string>{};
  for (const char* which : {"robust-ic", "robust-fmax"}) {
    const SweepOutcome o = sweep(which, mc);
    std::vector<double> level, fail, speed_std;
    for (std::size_t c = 0; c < o.cells.size(); ++c) {
      level.push_back(o.axes[0].values[c]);
      fail.push_back(o.cells[c].fail_fraction);
      speed_std.push_back(o.cells[c].speed_std);
    }
    const double trend = slope(level, fail);
    const bool rises = trend > 0.1 && fail.back() > fail.front();
    const std::string what = std::string(which) == "robust-ic" ? "initial state" : "F_max";
    claims.push_back(
        {"robustness to " + what + " (Fig. " + (what == "F_max" ? "8" : "7") + ")",
         "failure rate rises with noise",
         "failure rate per level " + join(fail) + " (slope " + num(trend) + " per unit of noise)", rises});
  }
  std::vector<double> all_p, all_cost, bounce_cost, crawl_cost;
  auto collect_costs = [&](const SweepOutcome& o) {
    for (const auto& c : o.cells) {
      if (!(c.fail_fraction < 0.5) || !std::isfinite(c.cost_mean) || !std::isfinite(c.p_mean)) continue;
      all_p.push_back(c.p_mean);
      all_cost.push_back(c.cost_mean);
      (c.bounce_fraction >= 0.5 ? bounce_cost : crawl_cost).push_back(c.cost_mean);
    }
  };
  auto grid = [&](const std::string& a1, const std::string& r1, const std::string& a2,
                  const std::string& r2) {
    std::vector<std::string> s = {"sweep." + a1 + "=" + r1, "sweep." + a2 + "=" + r2};
    if (a.quick) s.push_back("sweep.initial_states=4");
    return s;
  };
  const int n1 = a.quick ? 6 : 21, n2 = a.quick ? 9 : 31, ng = a.quick ? 5 : 19;
  auto range = [](double from, double to, int steps) {
    return "{from=" + num(from, 6) + ",to=" + num(to, 6) + ",steps=" + std::to_string(steps) + "}";
  };
  {
    const SweepOutcome o =
        sweep("phase-mg-fmax", grid("mg", range(0.5, 3.0, n1), "fmax", range(0.2, 3.2, n2)));
    collect_costs(o);
    const analysis::Limits L = o.limits.value();  // a two-axis grid has them
    const double up = L.upper.slope;
    const std::vector<double>& lower = L.lower.value;
    const std::vector<double>& upper = L.upper.value;
    claims.push_back(
        {"(mg, F_max) at gamma = 50 (Fig. 9a)", "F_max bounded below and above for stable motion",
         "lower limit " + join(lower) + "; upper limit " + join(upper) + " along mg",
         std::count_if(lower.begin(), lower.end(), [](double v) { return std::isfinite(v); }) > 0 &&
             std::count_if(upper.begin(), upper.end(), [](double v) { return std::isfinite(v); }) > 0});
    claims.push_back({"(mg, F_max) at gamma = 50 (Fig. 9a)",
                      "upper F_max limit grows with mg at slope about 0.7",
                      "slope " + num(up) + " (r2 " + (std::isnan(L.upper.r2) ? "n/a" : num(L.upper.r2)) +
                          "; MODEL §5 expects 0.5-0.6)",
                      std::abs(up - 0.7) < 0.15});
  }
  auto bounce_share = [](const SweepOutcome& o, int axis, bool low_half) {
    // mean bounce fraction over cells in the lower / upper half of one axis
    const std::size_t n0 = o.axes[0].values.size(), n1b = o.axes[1].values.size();
    double sum = 0;
    int cnt = 0;
    for (std::size_t i = 0; i < n0; ++i)
      for (std::size_t k = 0; k < n1b; ++k) {
        const std::size_t idx = axis == 0 ? i : k, n = axis == 0 ? n0 : n1b;
        if ((idx < n / 2) != low_half) continue;
        sum += o.cells[i * n1b + k].bounce_fraction;
        ++cnt;
      }
    return cnt ? sum / cnt : NAN;
  };
  {
    const SweepOutcome o =
        sweep("phase-gamma-fmax", grid("gamma", range(10, 100, ng), "fmax", range(0.2, 3.2, n2)));
    collect_costs(o);
    const double lo = bounce_share(o, 0, true), hi = bounce_share(o, 0, false);
    claims.push_back({"(gamma, F_max) at mg = 2 (Fig. 9b)", "bouncing needs inertia: it lives at low gamma",
                      "bounce fraction " + num(lo) + " (low gamma) vs " + num(hi) + " (high gamma)",
                      lo > hi});
  }
  {
    const SweepOutcome o =
        sweep("phase-gamma-mg", grid("gamma", range(10, 100, ng), "mg", range(0.5, 3.0, n1)));
    collect_costs(o);
    const double lo = bounce_share(o, 1, true), hi = bounce_share(o, 1, false);
    claims.push_back({"(gamma, mg) at F_max = 1.5 (Fig. 9c)", "bouncing needs enough weight (mg)",
                      "bounce fraction " + num(lo) + " (low mg) vs " + num(hi) + " (high mg)", hi > lo});
  }
  {
    const double r = pearson(all_p, all_cost);
    auto mean = [](const std::vector<double>& v) {
      return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    };
    claims.push_back(
        {"cost of locomotion (Fig. 10)", "cost correlates with the order parameter",
         "Pearson r(p, cost) = " + num(r) + " over " + std::to_string(all_p.size()) + " stable cells",
         r > 0.3});
    claims.push_back({"cost of locomotion (Fig. 10)", "bouncing costs more than crawling",
                      "mean cost " + num(mean(bounce_cost)) + " (bounce cells) vs " + num(mean(crawl_cost)) +
                          " (crawl cells)",
                      mean(bounce_cost) > mean(crawl_cost)});
  }

  // ---- the report -----------------------------------------------------------------------
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  md << "# podia reproduces *Sea star inspired crawling and bouncing*\n\n"
     << "podia " << PODIA_VERSION << ", " << (a.quick ? "quick (coarse grids, few runs)" : "full study")
     << ", " << num(wall, 3) << " s. Every figure below was made by this run; the model is MODEL.md's (the "
     << "paper's, with its sign fix), the failure rule MODEL.md §4's defaults (`"
     << analysis::to_json(analysis::Rule{}).dump() << "`).\n\n"
     << "A verdict **differs** is a finding to report, not an error: MODEL.md §5 lists where an independent "
     << "integrator already disagrees with the paper.\n\n"
     << "| figure | the paper's claim | podia measured | verdict |\n|---|---|---|---|\n";
  int agree = 0;
  for (const auto& c : claims) {
    md << "| " << c.figure << " | " << c.claim << " | " << c.measured << " | "
       << (c.agrees ? "agrees" : "**differs**") << " |\n";
    agree += c.agrees;
  }
  md << "\n" << agree << " of " << claims.size() << " claims agree.\n\n## Figures\n\n";
  for (const auto& r : runs) md << "- `" << r << "`: ![" << r << "](runs/" << r << "/run.png)\n";
  for (const char* s : {"robust-ic", "robust-fmax"})
    md << "- `" << s << "`: ![" << s << "](" << s << "/robustness.png)\n";
  for (const char* s : {"phase-mg-fmax", "phase-gamma-fmax", "phase-gamma-mg"})
    md << "- `" << s << "`: ![p](" << s << "/phase_p.png) ![bounce](" << s << "/phase_bounce.png) ![cost]("
       << s << "/cost_locomotion.png) ![cost of transport](" << s << "/cost_transport.png)\n";
  md << "\nEach folder also holds the tables (`results.csv`, `cells.csv`, `sweep.json`, or `trajectory.csv`, "
        "`events.csv`, `run.json`) with the config, seed, version and rule that made them.\n";
  OutputSet files{dir};
  files.open("REPORT.md") << md.str();
  files.commit();
  std::printf("podia reproduce: %d of %zu claims agree (%.1f s) -> %s\n", agree, claims.size(), wall,
              (dir / "REPORT.md").c_str());
  return 0;
}

}  // namespace podia
