#include "apps/reproduce_cmd.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analysis/claims.hpp"
#include "analysis/rule.hpp"
#include "analysis/stats.hpp"
#include "apps/boundary_cmd.hpp"
#include "apps/files.hpp"
#include "apps/out_folder.hpp"
#include "apps/reproduce_beyond.hpp"
#include "apps/simulate_cmd.hpp"
#include "apps/stand_cmd.hpp"
#include "apps/sweep_cmd.hpp"
#include "ensemble/boundary.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/random.hpp"
#include "ensemble/sweep.hpp"
#include "io/io.hpp"
#if PODIA_HAVE_RENDER
#include "render/phase_extras.hpp"
#endif
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {
namespace {

namespace fs = std::filesystem;
using Est = analysis::Estimate;
using analysis::Failure;
using analysis::Gait;
using analysis::RunMeasures;
using analysis::Verdict;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, int digits = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (!std::isfinite(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

/// What podia measured for one claim.
struct Measured {
  Est e;
  std::string text;  ///< the numbers behind the estimate, in words
};

/// A claim's bootstrap seed: its id hashed (FNV-1a), so each claim draws its own stream.
std::uint64_t seed_of(const std::string& id) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : id) h = (h ^ std::uint64_t(static_cast<unsigned char>(c))) * 1099511628211ULL;
  return h;
}

bool stable(const RunMeasures& m) { return m.failure == Failure::none; }

/// The runs of a sweep, with each run's cell coordinates.
struct Runs {
  const SweepOutcome& o;
  std::size_t K() const { return o.cells.empty() ? 0 : o.runs.size() / o.cells.size(); }
  std::size_t nb() const { return o.axes.size() > 1 ? o.axes[1].values.size() : 1; }
  double a(std::size_t run) const { return o.axes[0].values[(run / K()) / nb()]; }
  double b(std::size_t run) const { return o.axes.size() > 1 ? o.axes[1].values[(run / K()) % nb()] : kNan; }
  /// The values of `f` over runs with `keep`.
  std::vector<double> values(const std::function<bool(std::size_t, const RunMeasures&)>& keep,
                             const std::function<double(const RunMeasures&)>& f) const {
    std::vector<double> v;
    for (std::size_t r = 0; r < o.runs.size(); ++r)
      if (keep(r, o.runs[r]) && std::isfinite(f(o.runs[r]))) v.push_back(f(o.runs[r]));
    return v;
  }
  /// {k, n}: runs with `keep` (n) of which `hit` (k).
  std::pair<int, int> count(const std::function<bool(std::size_t, const RunMeasures&)>& keep,
                            const std::function<bool(const RunMeasures&)>& hit) const {
    int k = 0, n = 0;
    for (std::size_t r = 0; r < o.runs.size(); ++r)
      if (keep(r, o.runs[r])) {
        ++n;
        k += hit(o.runs[r]);
      }
    return {k, n};
  }
};

/// Text for a Markdown table cell: its pipes escaped.
std::string cell(std::string_view s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += '\\';
    o += c;
  }
  return o;
}

double cv(std::span<const double> v) { return analysis::stddev(v) / std::abs(analysis::mean(v)); }

std::string host_line(int threads) {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  std::string cpu = "?";
  std::ifstream ci("/proc/cpuinfo");
  for (std::string l; std::getline(ci, l);)
    if (l.rfind("model name", 0) == 0) {
      cpu = l.substr(l.find(':') + 2);
      break;
    }
  std::string load = "?";
  std::ifstream li("/proc/loadavg");
  if (li) {
    double l1 = 0;
    li >> l1;
    load = num(l1, 3);
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return std::string(host) + ", " + cpu + ", " + std::to_string(hw) + " hardware threads, " +
         (threads > 0 ? std::to_string(threads) : std::string("all")) + " used, load average " + load +
         " at the end";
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

/// What `podia boundary` wrote into `dir` before: those files only.
void clear_boundary_outputs(const fs::path& dir) {
  for (const char* f : {"results.csv", "boundary.csv", "probes.csv", "boundary.json", "boundary.png",
                        ".results.csv.partial", kBoundaryIdentityFile})
    io::remove_file(dir / f);
}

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
  const fs::path dir(a.out);
  check_out(a.out);
  if (a.threads < 0) throw ConfigError("--threads: must be >= 1");
  const auto lock = claim_out(dir);  // one podia per folder; the runs and sweeps lock their own
  claim_report_folder(dir);
  const ReproduceSizes Z = reproduce_sizes(a.quick);
  const double L = Z.level;
  std::map<std::string, Measured> got;
  auto put = [&](const std::string& id, Est e, std::string text) {
    if (!analysis::find_claim(id)) throw std::logic_error("reproduce: no claim '" + id + "' in the table");
    got[id] = {e, std::move(text)};
  };
  auto exact = [](double v, int n = 1) { return Est{v, v, v, n, true}; };
  auto boot = [&](const std::string& id, const std::vector<std::vector<double>>& groups,
                  const std::function<double(const std::vector<std::vector<double>>&)>& stat) {
    return analysis::bootstrap(groups, stat, L, Z.replicates, seed_of(id));
  };
  auto interval = [&](const Est& e) {
    return num(e.value) + (e.exact ? "" : " [" + num(e.lo) + ", " + num(e.hi) + "]");
  };
  auto say = [&](const std::string& what) { std::fprintf(stderr, "podia reproduce: %s\n", what.c_str()); };
  // where the time went: each stage's wall seconds
  std::vector<std::pair<std::string, double>> spent;
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto stage = std::chrono::steady_clock::now();
  auto lap = [&](const std::string& what) {
    spent.push_back({what, since(stage)});
    stage = std::chrono::steady_clock::now();
  };

  // ---- single runs: the paper's start (figures, and movies in the full study) ------------------
  const std::vector<std::string> runs = {"walker2",   "crawl",       "bounce",       "wavy-fine",
                                         "wavy-long", "stairs-wide", "stairs-narrow"};
  std::map<std::string, driver::RunOutput> ran;  // each run's outcome, typed (never read back from its files)
  for (const auto& r : runs) {
    say("run " + r);
    SimulateArgs s;
    s.preset = r;
    s.out = io::create_subfolders(dir, fs::path("runs") / r).string();  // a link there is refused
    s.movie = !a.quick &&
              (r == "walker2" || r == "crawl" || r == "bounce" || r == "wavy-fine" || r == "stairs-wide");
    s.quiet = true;
    s.units = a.units;
    run_simulate(s, &ran[r]);  // replaces an earlier run's files in that folder, nothing else
  }
  lap(a.quick ? "single runs" : "single runs and their movies");
  // the standing foot (podia stand)
  {
    say("stand");
    StandArgs s;
    s.out = io::create_subfolders(dir, "runs/stand").string();
    s.quiet = true;
    StandOutcome so;
    run_stand(s, &so);
    const auto& c = so.cycles;
    std::vector<double> ratio;
    for (std::size_t i = 1; i < c.size(); ++i) ratio.push_back(c[i].extension / c[i].contraction - 1);
    if (ratio.empty())
      put("stand.extension_slower", exact(kNan, 0), "no complete cycle: " + so.note);
    else
      put("stand.extension_slower", exact(analysis::mean(ratio)),
          "T_ext " + num(c.back().extension, 4) + ", T_con " + num(c.back().contraction, 4) + " (mg " +
              num(so.mg) + ", gamma " + num(so.gamma) + ", F_max " + num(so.fmax) + "; " +
              std::to_string(ratio.size()) + " cycles after the first)");
  }
  {
    const SimulateResult& w = ran.at("walker2").result;
    const RunMeasures wm = ran.at("walker2").verdict;
    const double x = w.final.body.x, t = w.final.t;
    std::vector<double> d0;
    std::vector<int> who;
    for (const EventRecord& e : w.events)
      if (e.kind == EventKind::detach && e.t > t / 2) {
        who.push_back(e.foot);
        if (e.foot == 0) d0.push_back(e.t);
      }
    int alt = 0;
    for (std::size_t i = 1; i < who.size(); ++i) alt += who[i] != who[i - 1];
    const double share = who.size() > 1 && stable(wm) && x > 0 ? double(alt) / double(who.size() - 1) : 0.0;
    put("walker.antiphase", exact(share),
        std::to_string(alt) + " of " + std::to_string(who.size() ? who.size() - 1 : 0) +
            " consecutive detachments alternate; x(" + num(t) + ") = " + num(x, 4));
    put("podia.walker_speed", exact(x / t), "x(" + num(t) + ") / " + num(t) + " = " + num(x / t));
    const double stride = d0.size() > 1 ? (d0.back() - d0.front()) / double(d0.size() - 1) : kNan;
    put("podia.walker_stride", exact(stride), "stride period " + num(stride));
  }
  const RunMeasures crawl = ran.at("crawl").verdict, bounce = ran.at("bounce").verdict;
  put("fig4.crawl_start", exact(crawl.gait == Gait::crawl ? 1 : 0),
      std::string(analysis::to_string(crawl.gait)) + ", p = " + num(crawl.mean_p) + ", speed " +
          num(crawl.mean_speed) + ", std y " + num(crawl.y_std));
  put("fig4.bounce_start", exact(bounce.gait == Gait::bounce ? 1 : 0),
      std::string(analysis::to_string(bounce.gait)) + ", p = " + num(bounce.mean_p) + ", peak share " +
          num(bounce.peak_share) + " at f = " + num(bounce.frequency));
  {
    // mean |F_a| per foot over [50, 100] from the samples (columns t, x, y, beta, W, theta, l, fa)
    auto mean_force = [](const SimulateResult& r) {
      double s = 0;
      int n = 0;
      for (std::size_t i = 0; i < r.rows(); ++i) {
        const double* row = &r.samples[i * r.columns()];
        if (row[0] < 50) continue;
        for (int f = 0; f < r.feet; ++f) s += std::abs(row[5 + 2 * r.feet + f]), ++n;
      }
      return n ? s / n : kNan;
    };
    const double fc = mean_force(ran.at("crawl").result), fb = mean_force(ran.at("bounce").result);
    put("fig4.crawl_forces_weaker", exact(fb / fc - 1),
        "mean |F_a| per foot: crawl " + num(fc) + ", bounce " + num(fb) + "; per unit of F_max " + num(fc) +
            " vs " + num(fb / 1.35) + " (the difference is F_max's)");
    // clusters: angles sorted, a new cluster where the gap exceeds pi/50
    auto non_block_share = [](const SimulateResult& r) {
      int hit = 0, n = 0;
      for (std::size_t i = 0; i < r.rows(); ++i) {
        const double* row = &r.samples[i * r.columns()];
        if (row[0] < 50) continue;
        std::vector<std::pair<double, int>> th;
        for (int f = 0; f < r.feet; ++f)
          if (std::isfinite(row[5 + f])) th.push_back({row[5 + f], f});
        std::sort(th.begin(), th.end());
        bool any = false;
        for (std::size_t s = 0; s < th.size();) {
          std::size_t e = s;
          while (e + 1 < th.size() && th[e + 1].first - th[e].first <= std::numbers::pi / 50) ++e;
          int lo = th[s].second, hi = th[s].second;
          for (std::size_t k = s; k <= e; ++k)
            lo = std::min(lo, th[k].second), hi = std::max(hi, th[k].second);
          any = any || (e > s && hi - lo != int(e - s));
          s = e + 1;
        }
        hit += any;
        ++n;
      }
      return std::pair{hit, n};
    };
    const auto [hb, nb] = non_block_share(ran.at("bounce").result);
    const auto [hc, nc] = non_block_share(ran.at("crawl").result);
    put("fig4.clusters_not_adjacent", exact(nb ? double(hb) / nb : kNan),
        std::to_string(hb) + " of " + std::to_string(nb) + " samples (crawl: " + std::to_string(hc) + " of " +
            std::to_string(nc) + ")");
  }
  {
    double worst = -1e300, best = 1e300;
    for (const char* t : {"wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow"}) {
      const RunMeasures m = ran.at(t).verdict;
      const bool ok = stable(m) && m.mean_speed > 0;
      std::string id = std::string("terrain.") + t;
      std::replace(id.begin(), id.end(), '-', '_');
      put(id, exact(ok ? 1 : 0),
          std::string(analysis::to_string(m.gait)) + ", speed " + num(m.mean_speed) + " (flat " +
              num(crawl.mean_speed) + ")");
      const double slow = 1 - m.mean_speed / crawl.mean_speed;
      worst = std::max(worst, slow);
      best = std::min(best, slow);
    }
    put("podia.terrain_slowdown", Est{worst, best, worst, 4, false},
        "slowdowns range " + num(100 * best, 2) + "-" + num(100 * worst, 2) +
            "% (the interval is the range)");
  }

  // ---- sweeps -----------------------------------------------------------------------------
  lap("the standing foot and the runs' measures");
  auto sweep = [&](const std::string& folder, const std::string& preset, std::vector<std::string> sets) {
    say("sweep " + folder);
    lap("statistics");
    SweepArgs s;
    s.preset = preset;
    s.sets = std::move(sets);
    s.out = io::create_subfolders(dir, folder).string();
    s.quiet = true;
    s.threads = a.threads;
    clear_sweep_outputs(s.out);
    SweepOutcome o;
    run_sweep(s, &o);
    lap("sweep " + folder + " (" + std::to_string(o.runs.size()) + " runs)");
    return o;
  };
  auto is = [](Gait g) { return [g](const RunMeasures& m) { return m.gait == g; }; };
  auto diff_means = [](const std::vector<std::vector<double>>& g) {
    return analysis::mean(g[0]) - analysis::mean(g[1]);
  };

  // random starts at F_max = 1 and 1.35 (how typical the paper's start is; crawl and bounce at one F_max)
  {
    const SweepOutcome o = sweep(
        "starts", "phase-mg-fmax",
        {"sweep.mg=[1.5]", "sweep.fmax=[1.0, 1.35]", "sweep.initial_states=" + std::to_string(Z.starts)});
    const Runs R{o};
    auto at = [&](double f) {
      return [&R, f](std::size_t r, const RunMeasures&) { return std::abs(R.b(r) - f) < 1e-9; };
    };
    auto at_gait = [&](double f, Gait g) {
      return [&R, f, g](std::size_t r, const RunMeasures& m) {
        return std::abs(R.b(r) - f) < 1e-9 && m.gait == g;
      };
    };
    const auto [c1, n1] = R.count(at(1.0), is(Gait::crawl));
    const auto [b1, m1] = R.count(at(1.0), is(Gait::bounce));
    const auto [c2, n2] = R.count(at(1.35), is(Gait::crawl));
    const auto [b2, m2] = R.count(at(1.35), is(Gait::bounce));
    auto of = [](int k, int n) { return std::to_string(k) + " of " + std::to_string(n); };
    put("fig4.crawl_typical", analysis::wilson(c1, n1, L),
        of(c1, n1) + " crawl (" + of(b1, n1) + " bounce, " + of(n1 - c1 - b1, n1) + " fail)");
    put("fig4.bounce_typical", analysis::wilson(b2, n2, L),
        of(b2, n2) + " bounce (" + of(c2, n2) + " crawl, " + of(n2 - c2 - b2, n2) + " fail)");
    put("podia.bounce_share_1", analysis::wilson(b1, m1, L), of(b1, m1) + " bounce at F_max = 1");
    put("podia.bounce_share_135", analysis::wilson(b2, m2, L), of(b2, m2) + " bounce at F_max = 1.35");
    auto field = [&](double f, Gait g, double RunMeasures::*p) {
      return R.values(at_gait(f, g), [p](const RunMeasures& m) { return m.*p; });
    };
    auto mean_of = [](const std::vector<std::vector<double>>& g) { return analysis::mean(g[0]); };
    {
      const auto v = field(1.0, Gait::crawl, &RunMeasures::mean_p);
      const Est e = boot("fig5b.crawl_p", {v}, mean_of);
      put("fig5b.crawl_p", e, "mean p of " + std::to_string(v.size()) + " crawls " + interval(e));
    }
    {
      const auto v = field(1.35, Gait::bounce, &RunMeasures::mean_p);
      const Est e = boot("fig5b.bounce_p", {v}, mean_of);
      put("fig5b.bounce_p", e, "mean p of " + std::to_string(v.size()) + " bounces " + interval(e));
    }
    auto compare = [&](const std::string& id, double fb, double fc, double RunMeasures::*p,
                       const char* what) {
      const auto vb = field(fb, Gait::bounce, p), vc = field(fc, Gait::crawl, p);
      const Est e = boot(id, {vb, vc}, diff_means);
      put(id, e,
          std::string(what) + ": bounces " + num(analysis::mean(vb)) + " (" + std::to_string(vb.size()) +
              ") vs crawls " + num(analysis::mean(vc)) + " (" + std::to_string(vc.size()) + ")");
    };
    compare("fig5a.bounce_frequency", 1.35, 1.35, &RunMeasures::peak_share, "peak share");
    compare("fig5a.bounce_amplitude", 1.35, 1.35, &RunMeasures::y_std, "std y");
    compare("speed.bounce_faster", 1.35, 1.35, &RunMeasures::mean_speed, "speed at F_max = 1.35");
    compare("speed.bounce_faster_across", 1.35, 1.0, &RunMeasures::mean_speed,
            "speed, bounce 1.35 vs crawl 1.0");
    compare("fig10.bounce_costs_more", 1.35, 1.35, &RunMeasures::cost_of_locomotion, "cost at F_max = 1.35");
    {
      const auto vc = field(1.0, Gait::crawl, &RunMeasures::mean_stroke),
                 vb = field(1.35, Gait::bounce, &RunMeasures::mean_stroke);
      const Est e = boot("stroke.crawl_longer", {vc, vb}, [](const std::vector<std::vector<double>>& g) {
        return analysis::mean(g[0]) / analysis::mean(g[1]) - 1;
      });
      put("stroke.crawl_longer", e,
          "mean stroke: crawls at 1.0 " + num(analysis::mean(vc)) + ", bounces at 1.35 " +
              num(analysis::mean(vb)) + "; the paper's start: " + num(crawl.mean_stroke) + " / " +
              num(bounce.mean_stroke) + " - 1 = " + num(crawl.mean_stroke / bounce.mean_stroke - 1));
    }
  }

  // robustness: the crawl start (Figs. 7-8) and the bounce start (S6-S9)
  const std::vector<std::string> mc = {"perturb.runs=" + std::to_string(Z.mc_runs)};
  std::vector<std::string> bounce_mc = mc;
  bounce_mc.push_back("model.fmax=1.35");
  const SweepOutcome ric = sweep("robust-ic", "robust-ic", mc), rfm = sweep("robust-fmax", "robust-fmax", mc);
  const SweepOutcome bic = sweep("robust-ic-bounce", "robust-ic", bounce_mc),
                     bfm = sweep("robust-fmax-bounce", "robust-fmax", bounce_mc);
  auto noisy = [](const Runs& R) {
    return [&R](std::size_t r, const RunMeasures&) { return R.a(r) > 1e-9; };
  };
  auto noisy_stable = [](const Runs& R) {
    return [&R](std::size_t r, const RunMeasures& m) { return R.a(r) > 1e-9 && stable(m); };
  };
  for (const auto& [fig, o] : {std::pair<std::string, const SweepOutcome*>{"fig7", &ric}, {"fig8", &rfm}}) {
    const Runs R{*o};
    const auto [kh, nh] = R.count([&](std::size_t r, const RunMeasures&) { return R.a(r) >= 0.4 - 1e-9; },
                                  [](const RunMeasures& m) { return !stable(m); });
    const auto [kl, nl] =
        R.count([&](std::size_t r, const RunMeasures&) { return std::abs(R.a(r) - 0.1) < 1e-9; },
                [](const RunMeasures& m) { return !stable(m); });
    std::vector<double> w;
    std::vector<int> k, n;
    std::string per;
    for (std::size_t c = 0; c < o->cells.size(); ++c) {
      const double lev = o->axes[0].values[c];
      const int fails = int(std::lround(o->cells[c].fail_fraction * o->cells[c].runs));
      per += (per.empty() ? "" : ", ") + std::to_string(fails);
      if (lev <= 1e-9) continue;
      w.push_back(lev);
      k.push_back(fails);
      n.push_back(o->cells[c].runs);
    }
    put(fig + ".failure_rises", analysis::newcombe(kh, nh, kl, nl, L),
        std::to_string(kh) + "/" + std::to_string(nh) + " fail at >= 0.4 vs " + std::to_string(kl) + "/" +
            std::to_string(nl) + " at 0.1; failures per level " + per + " of " + std::to_string(R.K()) +
            "; trend p = " + num(analysis::trend_p_value(w, k, n), 2));
    if (fig == "fig7") {
      const auto x = R.values(noisy_stable(R), [](const RunMeasures& m) { return m.x_displacement; });
      const auto y = R.values(noisy_stable(R), [](const RunMeasures& m) { return m.mean_height; });
      auto cv_of = [](const std::vector<std::vector<double>>& g) { return cv(g[0]); };
      const Est ex = boot("fig7.tight_x", {x}, cv_of), ey = boot("fig7.tight_y", {y}, cv_of);
      put("fig7.tight_x", ex,
          "x-displacement " + num(analysis::mean(x)) + " +- " + num(analysis::stddev(x)) + " over " +
              std::to_string(x.size()) + " stable runs");
      put("fig7.tight_y", ey,
          "mean height " + num(analysis::mean(y)) + " +- " + num(analysis::stddev(y)) + " over " +
              std::to_string(y.size()) + " stable runs");
      const auto [kf, nf] = R.count(noisy(R), [](const RunMeasures& m) { return !stable(m); });
      put("podia.robust_ic_rare", analysis::wilson(kf, nf, L),
          std::to_string(kf) + " of " + std::to_string(nf) + " runs at noise > 0 fail");
    }
  }
  {
    const Runs I{ric}, F{rfm};
    auto sd_ratio = [](const std::vector<std::vector<double>>& g) {
      return analysis::stddev(g[0]) / analysis::stddev(g[1]);
    };
    for (const auto& [id, p] :
         {std::pair<std::string, double RunMeasures::*>{"fig8.wider_x", &RunMeasures::x_displacement},
          {"fig8.wider_p", &RunMeasures::mean_p}}) {
      const auto vf = F.values(noisy_stable(F), [p](const RunMeasures& m) { return m.*p; });
      const auto vi = I.values(noisy_stable(I), [p](const RunMeasures& m) { return m.*p; });
      const Est e = boot(id, {vf, vi}, sd_ratio);
      put(id, e,
          "std " + num(analysis::stddev(vf)) + " (F_max noise, " + std::to_string(vf.size()) + " runs) vs " +
              num(analysis::stddev(vi)) + " (initial-angle noise, " + std::to_string(vi.size()) + ")");
    }
  }
  for (const auto& [kind, o] : {std::pair<std::string, const SweepOutcome*>{"ic", &bic}, {"fmax", &bfm}}) {
    const Runs R{*o};
    const auto [kw, nw] = R.count(
        [&](std::size_t r, const RunMeasures&) { return std::abs(R.a(r) - 0.1) < 1e-9; }, is(Gait::bounce));
    put("bounce.robust_weak_" + kind, analysis::wilson(kw, nw, L),
        std::to_string(kw) + " of " + std::to_string(nw) + " bounce at noise 0.1");
    const auto [ks, ns] =
        R.count([&](std::size_t r, const RunMeasures& m) { return R.a(r) >= 0.3 - 1e-9 && stable(m); },
                is(Gait::bounce));
    put("bounce.lost_strong_" + kind, analysis::wilson(ks, ns, L),
        std::to_string(ks) + " of " + std::to_string(ns) + " stable runs bounce at noise >= 0.3");
  }

  // movies S6-S9 (full study only): one representative run of each bounce-robustness study. The
  // noisy starts are the first run at noise 0.1 of robust-ic-bounce / robust-fmax-bounce, rebuilt
  // from the sweep's own draws (ensemble/sweep.cpp: the base start plus level x the run's normal
  // draw); the substrates are the bounce start on y = a sin(2 pi x) with a = 0.03 (weak) and 0.25
  // (strong), cells of substrate-bounce-fine.
  struct MovieRun {
    std::string paper, folder, what;
  };
  std::vector<MovieRun> robust_movies;
  if (!a.quick) {
    say("movies S6-S9");
    auto exact_list = [](const std::vector<double>& v) {
      std::string o = "[";
      char buf[40];
      for (std::size_t i = 0; i < v.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.17g", v[i]);
        o += (i ? ", " : "") + std::string(buf);
      }
      return o + "]";
    };
    const std::vector<double>& base = ran.at("bounce").result.theta0;
    const RunConfig& bounce_cfg = ran.at("bounce").config.run;  // the sweeps' base: the crawl at F_max 1.35
    const std::uint64_t seed = bounce_cfg.seed;
    auto noisy_run = [&](const SweepOutcome& o, bool ic) {
      // run index of the first run of the cell at level 0.1
      const Runs R{o};
      std::size_t r = o.runs.size();
      for (std::size_t k = 0; k < o.runs.size(); ++k)
        if (std::abs(R.a(k) - 0.1) < 1e-9) {
          r = k;
          break;
        }
      std::vector<std::string> sets;
      if (r < o.runs.size()) {
        std::vector<double> v;
        if (ic) {
          const double theta_max = std::numbers::pi / 3, lim = std::numbers::pi / 2 - 0.05;
          for (std::size_t n = 0; n < base.size(); ++n)
            v.push_back(std::clamp(
                base[n] + 0.1 * theta_max * random::normal(seed, std::uint64_t(r), random::theta_noise, n),
                -lim, lim));
          sets.push_back("theta0=" + exact_list(v));
        } else {
          for (std::size_t n = 0; n < bounce_cfg.fmax.size(); ++n)  // the sweep's loop (ensemble/sweep.cpp)
            v.push_back(std::max(
                0.0, bounce_cfg.fmax[n] *
                         (1.0 + 0.1 * random::normal(seed, std::uint64_t(r), random::fmax_noise, n))));
          sets.push_back("fmax=" + exact_list(v));
        }
      }
      return std::pair{r, sets};
    };
    struct Plan {
      std::string paper, folder, what;
      std::vector<std::string> sets;
      const SweepOutcome* from = nullptr;
      std::size_t run = 0;
    };
    std::vector<Plan> plans;
    {
      auto [r, sets] = noisy_run(bic, true);
      plans.push_back({"S6", "bounce-ic-noise",
                       "the bounce start, initial angles perturbed (std 0.1 theta_max)", sets, &bic, r});
    }
    {
      auto [r, sets] = noisy_run(bfm, false);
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
      std::string what = p.what + ": " + std::string(analysis::to_string(out.verdict.gait));
      what += ", x-displacement " + num(out.verdict.x_displacement, 6);
      if (p.from)
        what += " (run " + std::to_string(p.run) +
                " of the sweep: " + std::string(analysis::to_string(p.from->runs[p.run].gait)) + ", " +
                num(p.from->runs[p.run].x_displacement, 6) + ")";
      robust_movies.push_back({p.paper, p.folder, what});
    }
    lap("movies S6-S9");
  }

  // the bounce start on wavy substrates of rising amplitude (S6-S9): deterministic runs
  {
    int kw = 0, nw = 0, ks = 0, ns = 0;
    std::string seen;
    for (const char* wl : {"1.0", "5.0"}) {
      const SweepOutcome o = sweep(
          std::string("substrate-bounce-") + (wl[0] == '1' ? "fine" : "long"), "phase-mg-fmax",
          {"sweep.mg=[1.5]", "sweep.fmax=[1.35]", "model.terrain=\"wavy\"",
           std::string("model.wave_length=") + wl,
           "sweep.wave_amplitude=[0.01, 0.02, 0.03, 0.04, 0.05, 0.2, 0.25, 0.3]", "sweep.initial_states=1"});
      const auto& amp = o.axes.back().values;  // mg and F_max have one value each: cell c is amplitude c
      seen += std::string(seen.empty() ? "" : "; ") + "wavelength " + wl + ":";
      for (std::size_t c = 0; c < o.runs.size() && c < amp.size(); ++c) {
        const RunMeasures& m = o.runs[c];
        seen += " " + num(amp[c], 2) + " " + std::string(analysis::to_string(m.gait));
        if (amp[c] <= 0.05 + 1e-9) {
          ++nw;
          kw += m.gait == Gait::bounce;
        } else if (stable(m)) {
          ++ns;
          ks += m.gait == Gait::bounce;
        }
      }
    }
    put("bounce.robust_weak_substrate", exact(nw ? double(kw) / nw : kNan, nw),
        std::to_string(kw) + " of " + std::to_string(nw) + " bounce (" + seen + ")");
    put("bounce.lost_strong_substrate", exact(ns ? double(ks) / ns : kNan, ns),
        std::to_string(ks) + " of " + std::to_string(ns) + " stable runs bounce");
  }

  // ---- phase planes -----------------------------------------------------------------------
  auto range = [](double from, double to, int steps) {
    return "{from=" + num(from, 6) + ",to=" + num(to, 6) + ",steps=" + std::to_string(steps) + "}";
  };
  auto plane = [&](const std::string& preset, const std::string& a1, const std::string& r1,
                   const std::string& a2, const std::string& r2) {
    SweepOutcome o = sweep(preset, preset,
                           {"sweep." + a1 + "=" + r1, "sweep." + a2 + "=" + r2,
                            "sweep.initial_states=" + std::to_string(Z.states)});
#if PODIA_HAVE_RENDER
    render::render_phase_extras((dir / preset).string());  // phase_gait.png, phase_fail.png
#endif
    return o;
  };
  const SweepOutcome pa =
      plane("phase-mg-fmax", "mg", range(0.5, 3.0, Z.mg_steps), "fmax", range(0.2, 3.2, Z.fmax_steps));
  const SweepOutcome pb = plane("phase-gamma-fmax", "gamma", range(10, 100, Z.gamma_steps), "fmax",
                                range(0.2, 3.2, Z.fmax_steps));
  const SweepOutcome pc =
      plane("phase-gamma-mg", "gamma", range(10, 100, Z.gamma_steps), "mg", range(0.5, 3.0, Z.mg_steps));

  // The (mg, F_max) plane's limits found directly (podia boundary, preset boundary-mg-fmax): the
  // upper limit's slope and the lower limit's two regimes come from its columns' estimates.
  // Quick: 9 mg columns, resolution 0.05, 8 starts a probe (the full: the preset, 100 columns
  // to 0.01, 16 starts).
  const BoundaryResult bd = [&] {
    say("boundary boundary-mg-fmax");
    lap("statistics");
    BoundaryArgs b;
    b.preset = "boundary-mg-fmax";
    if (a.quick)
      b.sets = {"sweep.mg={from=0.5,to=3.0,steps=9}", "sweep.initial_states=8", "boundary.resolution=0.05"};
    b.out = io::create_subfolders(dir, "boundary-mg-fmax").string();
    b.over = (dir / "phase-mg-fmax").string();  // boundary.png over that plane's phase map
    b.quiet = true;
    b.threads = a.threads;
    clear_boundary_outputs(b.out);
    BoundaryResult r;
    run_boundary(b, &r);
    lap("boundary boundary-mg-fmax (" + std::to_string(r.runs) + " runs)");
    return r;
  }();
  // the t interval of the slope of one boundary kind's column estimates, over mg in [lo, hi)
  auto boundary_slope = [&](const std::string& kind, double lo, double hi, std::string& text) {
    std::vector<double> x, y;
    for (const BoundaryFit& f : bd.fits)
      if (f.kind == kind)
        for (std::size_t i = 0; i < f.curve.along.size(); ++i)
          if (std::isfinite(f.curve.value[i]) && f.curve.along[i] >= lo && f.curve.along[i] < hi)
            x.push_back(f.curve.along[i]), y.push_back(f.curve.value[i]);
    Est e = analysis::regression_slope(x, y, L);
    text = "podia boundary (boundary-mg-fmax/boundary.csv): " + kind + " limit at " +
           std::to_string(x.size()) + " mg columns" +
           (x.empty() ? "" : " in " + num(x.front(), 3) + " .. " + num(x.back(), 3)) + ", slope " +
           interval(e) + " (" + std::to_string(bd.runs) + " runs)";
    e.n = int(bd.runs);
    return e;
  };

  // Bootstrap of a plane's limits: resample each cell's runs, recompute cells and limits.
  auto limits_boot = [&](const std::string& id, const SweepOutcome& o,
                         const std::function<double(const analysis::Limits&)>& stat, double widen) {
    const Runs R{o};
    const std::size_t K = R.K();
    Est e;
    e.value = stat(o.limits.value());
    e.n = int(o.runs.size());
    analysis::SplitMix64 rng{seed_of(id)};
    std::vector<analysis::CellStats> cells(o.cells.size());
    std::vector<RunMeasures> pick(K);
    std::vector<double> reps;
    const int B = std::max(100, Z.replicates / 4);
    for (int b = 0; b < B; ++b) {
      for (std::size_t c = 0; c < o.cells.size(); ++c) {
        for (auto& m : pick) m = o.runs[c * K + rng.below(K)];
        cells[c] = analysis::cell_stats(pick);
      }
      const double s = stat(analysis::stability_limits(o.axes[0].values, o.axes[1].values, cells));
      if (std::isfinite(s)) reps.push_back(s);
    }
    if (reps.size() < 10 || !std::isfinite(e.value)) return Est{e.value, -INFINITY, INFINITY, e.n};
    std::sort(reps.begin(), reps.end());
    const double tail = (1 - L) / 2;
    e.lo = std::min(e.value, reps[std::size_t(tail * double(reps.size() - 1))]) - widen;
    e.hi = std::max(e.value, reps[std::size_t((1 - tail) * double(reps.size() - 1))]) + widen;
    return e;
  };
  auto share_rows = [](const std::vector<double>& v) {
    int k = 0;
    for (double x : v) k += std::isfinite(x);
    return v.empty() ? kNan : double(k) / double(v.size());
  };
  // crawl-then-bounce: per row (axis a), mean b of bounces minus of crawls, stable runs below the row's upper
  // limit
  auto crawl_then_bounce = [&](const std::string& id, const SweepOutcome& o) {
    const Runs R{o};
    const auto& up = o.limits->upper.value;
    std::vector<std::vector<double>> groups;
    for (std::size_t ia = 0; ia < o.axes[0].values.size(); ++ia) {
      std::vector<double> cr, bo;
      for (std::size_t r = 0; r < o.runs.size(); ++r) {
        if ((r / R.K()) / R.nb() != ia || !stable(o.runs[r])) continue;
        if (std::isfinite(up[ia]) && R.b(r) > up[ia]) continue;
        (o.runs[r].gait == Gait::bounce ? bo : cr).push_back(R.b(r));
      }
      if (cr.size() >= 2 && bo.size() >= 2) {
        groups.push_back(bo);
        groups.push_back(cr);
      }
    }
    if (groups.empty()) {
      put(id, Est{kNan, kNan, kNan, 0}, "no row with both crawls and bounces");
      return;
    }
    auto stat = [](const std::vector<std::vector<double>>& g) {
      double s = 0;
      for (std::size_t i = 0; i < g.size(); i += 2) s += analysis::mean(g[i]) - analysis::mean(g[i + 1]);
      return s / double(g.size() / 2);
    };
    const Est e = boot(id, groups, stat);
    put(id, e,
        "mean F_max of bounces minus crawls, averaged over " + std::to_string(groups.size() / 2) +
            " rows: " + interval(e));
  };
  auto bounce_share_diff = [&](const std::string& id, const SweepOutcome& o, int axis,
                               const std::function<bool(double)>& first,
                               const std::function<bool(double)>& second, const std::string& names) {
    const Runs R{o};
    auto coord = [&](std::size_t r) { return axis == 0 ? R.a(r) : R.b(r); };
    const auto [k1, n1] = R.count(
        [&](std::size_t r, const RunMeasures& m) { return first(coord(r)) && stable(m); }, is(Gait::bounce));
    const auto [k2, n2] = R.count(
        [&](std::size_t r, const RunMeasures& m) { return second(coord(r)) && stable(m); }, is(Gait::bounce));
    const auto [f1, t1] = R.count([&](std::size_t r, const RunMeasures&) { return first(coord(r)); },
                                  [](const RunMeasures& m) { return !stable(m); });
    const auto [f2, t2] = R.count([&](std::size_t r, const RunMeasures&) { return second(coord(r)); },
                                  [](const RunMeasures& m) { return !stable(m); });
    put(id, analysis::newcombe(k1, n1, k2, n2, L),
        names + ": " + std::to_string(k1) + "/" + std::to_string(n1) + " vs " + std::to_string(k2) + "/" +
            std::to_string(n2) + " stable runs bounce (failed, excluded: " + std::to_string(f1) + "/" +
            std::to_string(t1) + " and " + std::to_string(f2) + "/" + std::to_string(t2) + ")");
  };
  {
    const Runs R{pa};
    const double fmin = pa.axes[1].values.front();
    const auto [kf, nf] =
        R.count([&](std::size_t r, const RunMeasures&) { return std::abs(R.b(r) - fmin) < 1e-9; },
                [](const RunMeasures& m) { return !stable(m); });
    put("fig9a.weak_unstable", analysis::wilson(kf, nf, L),
        std::to_string(kf) + " of " + std::to_string(nf) + " runs fail at F_max = " + num(fmin));
    const analysis::Limits& Lm = pa.limits.value();
    const Est su = limits_boot(
        "fig9a.strong_unstable", pa, [&](const analysis::Limits& l) { return share_rows(l.upper.value); }, 0);
    put(
        "fig9a.strong_unstable", su, "upper limit per mg row: " + [&] {
          std::string s;
          for (double v : Lm.upper.value) s += (s.empty() ? "" : ", ") + num(v, 2);
          return s;
        }());
    crawl_then_bounce("fig9a.crawl_then_bounce", pa);
    bounce_share_diff(
        "fig9a.bounce_min_weight", pa, 0, [](double mg) { return mg >= 1.5 - 1e-9; },
        [](double mg) { return mg <= 0.75 + 1e-9; }, "mg >= 1.5 vs mg <= 0.75");
    const auto [kt, nt] = R.count([](std::size_t, const RunMeasures& m) { return stable(m); },
                                  [](const RunMeasures& m) { return m.mean_p >= 0.5 && m.mean_p < 0.9; });
    put("fig9a.abrupt_jump", analysis::wilson(kt, nt, L),
        std::to_string(kt) + " of " + std::to_string(nt) + " stable runs have p in [0.5, 0.9)");
    {
      std::string ut;
      const Est us = boundary_slope("upper", -1e300, 1e300, ut);
      put("fig9a.upper_slope", us, ut);
      put("podia.upper_slope", us, ut);
      for (const bool light : {true, false}) {
        std::string t;
        const Est e = boundary_slope("lower", light ? -1e300 : 1.75, light ? 1.75 : 1e300, t);
        put(light ? "fig9a.lower_rises_light" : "fig9a.lower_flat_heavy", e, t);
      }
    }
  }
  {
    const Est e = limits_boot(
        "fig9b.bounded", pb,
        [](const analysis::Limits& l) {
          int k = 0;
          for (std::size_t i = 0; i < l.lower.value.size(); ++i)
            k += std::isfinite(l.lower.value[i]) && std::isfinite(l.upper.value[i]);
          return l.lower.value.empty() ? kNan : double(k) / double(l.lower.value.size());
        },
        0);
    const auto& lm = pb.limits.value();
    std::string s;
    for (std::size_t i = 0; i < lm.lower.value.size(); ++i)
      s += (s.empty() ? "" : ", ") + num(lm.lower.value[i], 2) + "-" + num(lm.upper.value[i], 2);
    put("fig9b.bounded", e, "stable F_max band per gamma row: " + s);
    crawl_then_bounce("fig9b.crawl_then_bounce", pb);
    bounce_share_diff(
        "fig9b.gamma_brings_crawl_back", pb, 0, [](double g) { return g <= 40 + 1e-9; },
        [](double g) { return g >= 70 - 1e-9; }, "gamma <= 40 vs gamma >= 70");
  }
  {
    bounce_share_diff(
        "fig9c.gamma_shrinks_bounce", pc, 0, [](double g) { return g <= 40 + 1e-9; },
        [](double g) { return g >= 70 - 1e-9; }, "gamma <= 40 vs gamma >= 70");
    bounce_share_diff(
        "fig9c.light_bounce_heavy_crawl", pc, 1, [](double mg) { return mg <= 1.5 + 1e-9; },
        [](double mg) { return mg >= 2 - 1e-9; }, "mg <= 1.5 vs mg >= 2");
  }
  {
    std::vector<double> p, cost;
    for (const SweepOutcome* o : {&pa, &pb, &pc})
      for (const RunMeasures& m : o->runs)
        if (stable(m) && std::isfinite(m.mean_p) && std::isfinite(m.cost_of_locomotion)) {
          p.push_back(m.mean_p);
          cost.push_back(m.cost_of_locomotion);
        }
    std::vector<double> idx(p.size());
    std::iota(idx.begin(), idx.end(), 0.0);
    const Est e = boot("fig10.cost_correlates_p", {idx}, [&](const std::vector<std::vector<double>>& g) {
      std::vector<double> a, b;
      for (double i : g[0]) a.push_back(p[std::size_t(i)]), b.push_back(cost[std::size_t(i)]);
      return analysis::spearman(a, b);
    });
    put("fig10.cost_correlates_p", e,
        "Spearman rho " + interval(e) + " over " + std::to_string(p.size()) + " stable runs");
  }

  // ---- the report -----------------------------------------------------------------------
  lap("statistics");
  const std::string beyond = reproduce_beyond(dir, a.quick, a.threads, L);  // podia's own studies
  lap("beyond the paper's sweeps");
  double stats_s = 0;
  std::string where_time;
  for (const auto& [what, sec] : spent)
    if (what == "statistics")
      stats_s += sec;
    else
      where_time += (where_time.empty() ? "" : "; ") + what + " " + num(sec, 3) + " s";
  where_time += "; statistics (bootstraps) " + num(stats_s, 3) + " s";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  const std::string pct = num(100 * L, 3) + "%";
  md << "# podia reproduces *Sea star inspired crawling and bouncing*\n\n"
     << "podia " << PODIA_VERSION << ", " << (a.quick ? "quick (coarse grids, fewer runs)" : "full study")
     << ". The report took " << num(wall, 3) << " s on " << host_line(a.threads)
     << ". Where the time went: " << where_time << ".\n\n"
     << "The model is docs/model.md's (the paper's, with its sign fix); the failure rule docs/model.md §4's "
        "defaults (`"
     << analysis::to_json(analysis::Rule{}).dump() << "`). Each verdict comes from its interval (" << pct
     << (a.quick ? "; the quick study uses 99% intervals so that its calls are conservative" : "")
     << "): **agrees** when the whole interval is on the paper's side of the rule, **differs** when it is "
     << "wholly on the other side, *inconclusive* when it spans the decision point. A fraction's interval is "
     << "Wilson's, a difference of fractions Newcombe's, a mean, ratio or correlation a seeded percentile "
     << "bootstrap (" << Z.replicates << " replicates), a stability limit a bootstrap over each cell's runs "
     << "widened by the grid step, a slope of the boundary search's columns a regression t interval. A "
     << "deterministic measurement of one run has no interval. See docs/reproduce.md for every rule.\n\n"
     << (a.units == "asterias"
             ? "The runs' figures (runs/*/run.png) are labelled in the paper's Table 1 units (mm, s, mN; "
               "docs/model.md §7); every number in this report is in model units.\n\n"
             : "")
     << "Sizes: " << Z.starts << " random starts at each of F_max = 1 and 1.35; " << Z.mc_runs
     << " runs a noise level; phase planes " << Z.mg_steps << " mg x " << Z.fmax_steps << " F_max, "
     << Z.gamma_steps << " gamma x " << Z.fmax_steps << " F_max, " << Z.gamma_steps << " gamma x "
     << Z.mg_steps << " mg, " << Z.states << " initial states a cell.\n\n";
  int count[4] = {0, 0, 0, 0};
  auto table = [&](analysis::Source src) {
    md << "| claim | where | the paper says | podia measures | runs | estimate [" << pct
       << " interval] | rule | verdict | measured |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const analysis::ClaimSpec& c : analysis::claims()) {
      if (c.source != src) continue;
      const auto it = got.find(std::string(c.id));
      Verdict v = Verdict::not_run;
      std::string est = "-", n = "-", measured;
      if (it != got.end()) {
        const Est& e = it->second.e;
        v = analysis::decide(e, c.decision);
        est = e.exact ? num(e.value) + " (exact)" : num(e.value) + " [" + num(e.lo) + ", " + num(e.hi) + "]";
        n = std::to_string(e.n);
        measured = it->second.text;
      } else {
        measured = c.why_not.empty() ? std::string("not computed by this report") : std::string(c.why_not);
      }
      ++count[int(v)];
      const std::string vs = v == Verdict::differs ? "**differs**" : std::string(analysis::to_string(v));
      const std::string how =
          c.why_not.empty() ? cell(c.measure) + "; " + cell(c.statistic) : std::string("-");
      md << "| `" << c.id << "` | " << cell(c.where) << " | " << cell(c.says) << " | " << how << " | " << n
         << " | " << est << " | "
         << (v == Verdict::not_run ? std::string("-") : analysis::describe(c.decision)) << " | " << vs
         << " | " << cell(measured) << " |\n";
    }
  };
  md << "## The paper's claims\n\n";
  table(analysis::Source::paper);
  const int paper_total = count[0] + count[1] + count[2] + count[3];
  const int paper[4] = {count[0], count[1], count[2], count[3]};
  md << "\n"
     << count[0] << " agree, " << count[1] << " differ, " << count[2] << " inconclusive, " << count[3]
     << " not run, of " << paper_total << " claims.\n\n"
     << "A verdict **differs** is a finding to report, not an error.\n\n"
     << "## podia's own expectations (docs/model.md §5: podia's earlier measurements, not claims of the "
        "paper)\n\n";
  table(analysis::Source::podia);
  md << "\n## Figures\n\n";
  for (const auto& r : runs) md << "- `" << r << "`: ![" << r << "](runs/" << r << "/run.png)\n";
  md << "- `stand`: the standing foot's trace and cycle times in `runs/stand/` (`trace.csv`, `cycles.csv`)\n";
  for (const char* s : {"robust-ic", "robust-fmax", "robust-ic-bounce", "robust-fmax-bounce"})
    md << "- `" << s << "`: ![" << s << "](" << s << "/robustness.png)\n";
  for (const char* s : {"phase-mg-fmax", "phase-gamma-fmax", "phase-gamma-mg"})
    md << "- `" << s << "`: ![gait](" << s << "/phase_gait.png) ![bounce](" << s << "/phase_bounce.png) ![p]("
       << s << "/phase_p.png) ![failures](" << s << "/phase_fail.png) ![cost](" << s
       << "/cost_locomotion.png)\n";
  md << "- `boundary-mg-fmax`: ![boundary](boundary-mg-fmax/boundary.png) (podia boundary: the F_max limits "
        "and "
        "the transition at each mg, with their intervals, over the (mg, F_max) gait map)\n";
  md << "\nThe phase maps: the gait (unstable where at least half a cell's runs fail, else the majority of "
        "its "
        "stable runs), the bounce fraction, the mean p, the failure fraction, and the cost of locomotion. "
        "The cost of transport (results.csv) is the same map times the metric window's length (20 at "
        "t = 100): cost of transport = W / distance, cost of locomotion = (W / window) / distance, so only "
        "one is drawn.\n";
  {
    // the paper's supplemental movies beside podia's
    md << "\n## Movies\n\n";
    if (a.quick) {
      md << "The quick study makes no movies; `podia reproduce` (full) writes one for each of the paper's "
            "supplemental movies S1-S9.\n";
    } else {
      auto movie_of = [&](const std::string& folder) {
        for (const char* f : {"run.mp4", "run.avi"})
          if (fs::exists(dir / "runs" / folder / f)) return "runs/" + folder + "/" + f;
        return std::string("(no movie written)");
      };
      const std::pair<const char*, const char*> first[] = {
          {"S1", "walker2"}, {"S2", "crawl"}, {"S3", "bounce"}, {"S4", "wavy-fine"}, {"S5", "stairs-wide"}};
      md << "| paper | podia's movie | the run |\n|---|---|---|\n";
      for (const auto& [sn, f] : first)
        md << "| " << sn << " | `" << movie_of(f) << "` | preset `" << f << "` |\n";
      for (const auto& m : robust_movies)
        md << "| " << m.paper << " | `" << movie_of(m.folder) << "` | " << cell(m.what) << " |\n";
      md << "\nThe paper cites S6-S9 together for the bounce's robustness to noise and to the substrate "
            "without saying which is which; podia's order is initial-angle noise, F_max noise, a weak and a "
            "strong wavy substrate. Each is one run: the first run at noise 0.1 of `robust-ic-bounce` / "
            "`robust-fmax-bounce` (its start rebuilt from the sweep's seeded draws; the gait in brackets is "
            "the sweep's own gait and x-displacement for that run, which the movie's run must match), and "
            "the bounce start on wavy ground of amplitude 0.03 and 0.25.\n";
    }
  }
  md << "\nEach folder also holds the tables (`results.csv`, `cells.csv`, `sweep.json`, or `trajectory.csv`, "
        "`events.csv`, `run.json`) with the config, seed, version and rule that made them; `starts/` holds "
        "the random starts at F_max = 1 and 1.35, `substrate-bounce-fine/` and `substrate-bounce-long/` the "
        "bounce "
        "start on wavy substrates.\n";
  md << "\n" << beyond;
  OutputSet files{dir};
  files.open("REPORT.md") << md.str();
  files.commit();
  std::printf(
      "podia reproduce: of %d paper claims %d agree, %d differ, %d inconclusive, %d not run (%.1f s) -> %s\n",
      paper_total, paper[0], paper[1], paper[2], paper[3], wall, (dir / "REPORT.md").c_str());
  return 0;
}

}  // namespace podia
