#include "apps/reproduce_beyond.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/stats.hpp"
#include "apps/out_folder.hpp"
#include "apps/sweep_cmd.hpp"
#include "io/io.hpp"
#if PODIA_HAVE_RENDER
#include "render/phase_extras.hpp"
#endif

namespace podia {
namespace {

namespace fs = std::filesystem;
using analysis::Failure;
using analysis::Gait;
using analysis::RunMeasures;

std::string num(double v, int digits = 3) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string exact_text(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

bool stable(const RunMeasures& m) { return m.failure == Failure::none; }
double pull_share(const RunMeasures& m) {
  const double total = m.push_work + m.pull_work;
  return total > 0 ? m.pull_work / total : std::nan("");
}

/// A sweep's runs by cell: axis values of run r, runs of cell (i, j).
struct Grid {
  SweepOutcome o;
  std::size_t K() const { return o.cells.empty() ? 0 : o.runs.size() / o.cells.size(); }
  std::size_t n0() const { return o.axes.empty() ? 1 : o.axes[0].values.size(); }
  std::size_t n1() const { return o.axes.size() > 1 ? o.axes[1].values.size() : 1; }
  double v0(std::size_t i) const { return o.axes[0].values[i]; }
  double v1(std::size_t j) const { return o.axes[1].values[j]; }
  std::vector<const RunMeasures*> cell(std::size_t i, std::size_t j) const {
    std::vector<const RunMeasures*> v;
    const std::size_t c = i * n1() + j;
    for (std::size_t k = 0; k < K(); ++k) v.push_back(&o.runs[c * K() + k]);
    return v;
  }
};

/// The study text's statistics at one interval level.
struct Stats {
  double level;
  /// "k/n = f [lo, hi]" (Wilson).
  std::string frac(int k, int n) const {
    if (n == 0) return "0/0";
    const analysis::Estimate e = analysis::wilson(k, n, level);
    return std::to_string(k) + "/" + std::to_string(n) + " = " + num(e.value, 2) + " [" + num(e.lo, 2) +
           ", " + num(e.hi, 2) + "]";
  }
  /// "m [lo, hi] (n)" (Student t), "m (1 run)" or "-" for none.
  std::string mean(const std::vector<double>& v) const {
    if (v.empty()) return "- (no run)";
    const double m = analysis::mean(v);
    if (v.size() < 2) return num(m) + " (1 run)";
    const double h =
        analysis::t_quantile(level, int(v.size()) - 1) * analysis::stddev(v) / std::sqrt(double(v.size()));
    return num(m) + " [" + num(m - h) + ", " + num(m + h) + "] (" + std::to_string(v.size()) + ")";
  }
};

std::vector<double> of(const std::vector<const RunMeasures*>& runs,
                       const std::function<bool(const RunMeasures&)>& keep,
                       const std::function<double(const RunMeasures&)>& f) {
  std::vector<double> v;
  for (const RunMeasures* m : runs)
    if (keep(*m) && std::isfinite(f(*m))) v.push_back(f(*m));
  return v;
}

int count(const std::vector<const RunMeasures*>& runs, const std::function<bool(const RunMeasures&)>& hit) {
  int k = 0;
  for (const RunMeasures* m : runs) k += hit(*m);
  return k;
}

class Beyond {
 public:
  Beyond(const fs::path& dir, bool quick, int threads, double level)
      : dir_(dir), quick_(quick), threads_(threads), st_{level} {}

  std::string run() {
    md_ << "## Beyond the paper (podia's own studies, not claims of the paper)\n\n"
        << "The paper's next steps (its closing paragraph and Table 1) as podia models them (docs/model.md "
           "§7): "
           "a push/pull bias, inclined substrates, attachment that can fail, rough ground and many feet. "
           "Each study is a sweep preset (`podia sweep --preset NAME`); a fraction's interval is Wilson's, a "
           "mean's Student's t, both at "
        << num(100 * st_.level, 3) << "%. Agreement with experiments is not required: these are what the "
        << "model does.";
    if (quick_)
      md_ << " **Quick report: each study is a tiny version (two or four cells, one start a cell; many-feet "
             "N = 10 and 30 only), enough to show the section works, too small for its numbers to mean much. "
             "Run `podia reproduce` without --quick for the studies.**";
    md_ << "\n\n";
    incline_bias();
    adhesion();
    rough();
    many_feet();
    return md_.str();
  }

 private:
  fs::path dir_;
  bool quick_;
  int threads_;
  Stats st_;
  std::ostringstream md_;

  Grid sweep(const std::string& folder, const std::string& preset, std::vector<std::string> sets) {
    std::fprintf(stderr, "podia reproduce: sweep %s\n", folder.c_str());
    SweepArgs s;
    s.preset = preset;
    s.sets = std::move(sets);
    s.out = io::create_subfolders(dir_, folder).string();  // a link there is refused
    s.quiet = true;
    s.threads = threads_;
    for (const char* f :
         {"results.csv", "cells.csv", "sweep.json", ".results.csv.partial", kSweepIdentityFile})
      io::remove_file(dir_ / folder / f);
    for (const char* f : kSweepImages) io::remove_file(dir_ / folder / f);
    Grid g;
    run_sweep(s, &g.o);
#if PODIA_HAVE_RENDER
    if (g.o.axes.size() == 2) render::render_phase_extras(s.out);  // phase_gait.png, phase_fail.png
#endif
    return g;
  }

  void figures(const std::string& folder) {
    std::string line;
    for (const char* f : {"phase_gait.png", "phase_fail.png", "phase_p.png", "sweep_1d.png"})
      if (fs::exists(dir_ / folder / f)) line += " ![" + std::string(f) + "](" + folder + "/" + f + ")";
    if (!line.empty()) md_ << "Figures (`" << folder << "/`):" << line << "\n\n";
  }

  void incline_bias() {
    const Grid g =
        sweep("incline-bias", "incline-bias",
              quick_ ? std::vector<std::string>{"sweep.incline=[0.0, 90.0]", "sweep.bias=[-0.45, 0.0]",
                                                "sweep.initial_states=1"}
                     : std::vector<std::string>{});
    md_ << "### Push/pull bias on slopes and walls (`incline-bias`)\n\n"
        << g.o.runs.size() << " runs: the crawl start at F_max = 2, incline alpha x bias b, " << g.K()
        << " starts a cell, no adhesion or friction limit. A run climbs when it is stable; its speed is "
           "along the substrate (up it). Stable runs per cell:\n\n| alpha \\ b |";
    for (std::size_t j = 0; j < g.n1(); ++j) md_ << " " << num(g.v1(j)) << " |";
    md_ << "\n|---|";
    for (std::size_t j = 0; j < g.n1(); ++j) md_ << "---|";
    md_ << "\n";
    for (std::size_t i = 0; i < g.n0(); ++i) {
      md_ << "| " << num(g.v0(i)) << " |";
      for (std::size_t j = 0; j < g.n1(); ++j) {
        const auto c = g.cell(i, j);
        md_ << " " << count(c, stable) << "/" << c.size() << " |";
      }
      md_ << "\n";
    }
    md_ << "\nThe bias that climbs best at each angle (most stable runs, then the faster), with its stable "
           "fraction, speed, the pulling feet's share of the active work and the share of feet pulling "
           "(stable runs):\n\n| alpha | best b | stable | speed | pull share of work | feet pulling |\n"
           "|---|---|---|---|---|---|\n";
    std::vector<double> flat_share, wall_share;
    for (std::size_t i = 0; i < g.n0(); ++i) {
      std::size_t best = 0;
      int best_k = -1;
      double best_v = -1e300;
      for (std::size_t j = 0; j < g.n1(); ++j) {
        const auto c = g.cell(i, j);
        const int k = count(c, stable);
        const auto v = of(c, stable, [](const RunMeasures& m) { return m.mean_speed; });
        const double s = v.empty() ? -1e300 : analysis::mean(v);
        if (k > best_k || (k == best_k && s > best_v)) {
          best = j;
          best_k = k;
          best_v = s;
        }
      }
      const auto c = g.cell(i, best);
      const auto share = of(c, stable, pull_share);
      if (g.v0(i) == 0.0) flat_share = share;
      if (g.v0(i) == 90.0) wall_share = share;
      md_ << "| " << num(g.v0(i)) << " | " << num(g.v1(best)) << " | " << st_.frac(best_k, int(c.size()))
          << " | " << st_.mean(of(c, stable, [](const RunMeasures& m) { return m.mean_speed; })) << " | "
          << st_.mean(share) << " | "
          << st_.mean(of(c, stable, [](const RunMeasures& m) { return m.pull_fraction; })) << " |\n";
    }
    md_ << "\nPush vs pull: at each angle's best bias the pulling feet do a share " << st_.mean(flat_share)
        << " of the active work on the level and " << st_.mean(wall_share) << " on the wall";
    if (flat_share.size() > 1 && wall_share.size() > 1) {
      const double a = analysis::mean(flat_share), b = analysis::mean(wall_share);
      md_ << (b > a ? " (more pulling on the wall" : " (no more pulling on the wall")
          << ", as measured here; the experiments the paper cites suggest pushing on flat ground and "
             "pulling on walls)";
    }
    md_ << ".\n\n";
    figures("incline-bias");
  }

  void adhesion() {
    const Grid g = sweep("adhesion", "adhesion",
                         quick_ ? std::vector<std::string>{"sweep.adhesion=[2.0, 8.0]", "sweep.fmax=[2.0]",
                                                           "sweep.initial_states=1"}
                                : std::vector<std::string>{});
    auto climbs = [](const RunMeasures& m) { return stable(m) && m.mean_speed > 0; };
    md_ << "### Adhesion on a wall (`adhesion`)\n\n"
        << g.o.runs.size()
        << " runs: the crawl start on a vertical wall (alpha = 90, b = -0.45), adhesion limit A x "
        << "F_max, " << g.K()
        << " starts a cell. A run climbs when it is stable and moves up the wall. Climbing runs "
        << "per cell, the smallest A at which any run climbs (with that cell's climbing fraction and "
           "let-go's a "
           "run), and the pull peak F_pull = F_max (1 - b) beside it:\n\n| F_max | F_pull |";
    for (std::size_t i = 0; i < g.n0(); ++i) md_ << " A = " << num(g.v0(i)) << " |";
    md_ << " smallest A that climbs | let-go's a run there |\n|---|---|";
    for (std::size_t i = 0; i < g.n0(); ++i) md_ << "---|";
    md_ << "---|---|\n";
    std::vector<double> ratio;  // smallest A / F_pull
    for (std::size_t j = 0; j < g.n1(); ++j) {
      const double pull = g.v1(j) * (1 + 0.45);
      md_ << "| " << num(g.v1(j)) << " | " << num(pull) << " |";
      int found = -1;
      for (std::size_t i = 0; i < g.n0(); ++i) {
        const auto c = g.cell(i, j);
        const int k = count(c, climbs);
        md_ << " " << k << "/" << c.size() << " |";
        if (found < 0 && k > 0) found = int(i);
      }
      if (found < 0) {
        md_ << " none up to " << num(g.v0(g.n0() - 1)) << " | - |\n";
      } else {
        const auto c = g.cell(std::size_t(found), j);
        ratio.push_back(g.v0(std::size_t(found)) / pull);
        md_ << " " << num(g.v0(std::size_t(found))) << " (" << st_.frac(count(c, climbs), int(c.size()))
            << ") | "
            << st_.mean(of(
                   c, [](const RunMeasures&) { return true; },
                   [](const RunMeasures& m) { return double(m.adhesion_detachments); }))
            << " |\n";
      }
    }
    md_ << "\nA foot lets go when its tension passes A (docs/model.md §7, attachment that can fail; "
           "`adhesion_detachments` in results.csv counts them) and plants again where its swing ray lands. "
           "The "
           "largest A is far above any foot's tension: the wall with no limit.";
    if (!ratio.empty()) {
      const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
      md_ << " The smallest A that climbs is " << num(*lo, 2) << " to " << num(*hi, 2)
          << " times the pull peak over these F_max (on the grid's steps)"
          << (*lo >= 0.7 && *hi <= 1.5 ? ": a foot must hold about its own peak pull." : ".");
    }
    md_ << "\n\n";
    figures("adhesion");
  }

  void rough() {
    const Grid g =
        sweep("rough", "rough",
              quick_ ? std::vector<std::string>{"sweep.rough_rms=[0.0, 0.2]", "sweep.initial_states=1"}
                     : std::vector<std::string>{});
    md_ << "### Rough ground (`rough`)\n\n"
        << g.o.runs.size()
        << " runs: seeded rough ground (correlation length 1) of RMS height h, at the crawl "
        << "(F_max = 1) and the bounce (F_max = 1.35) start, " << g.K()
        << " starts a cell.\n\n| h | F_max | failed | speed (stable) | mean p (stable) "
           "|\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < g.n0(); ++i)
      for (std::size_t j = 0; j < g.n1(); ++j) {
        const auto c = g.cell(i, j);
        md_ << "| " << num(g.v0(i)) << " | " << num(g.v1(j)) << " | "
            << st_.frac(count(c, [](const RunMeasures& m) { return !stable(m); }), int(c.size())) << " | "
            << st_.mean(of(c, stable, [](const RunMeasures& m) { return m.mean_speed; })) << " | "
            << st_.mean(of(c, stable, [](const RunMeasures& m) { return m.mean_p; })) << " |\n";
      }
    md_ << "\n";
    figures("rough");
  }

  void many_feet() {
    const std::vector<int> Ns = quick_ ? std::vector<int>{10, 30} : std::vector<int>{10, 30, 100, 300, 1000};
    md_ << "### Many feet (`many-feet`)\n\n"
        << "N feet under the asterias scaling rule (F_max = mg / (0.1 N), k_p = 10 / N, d = 10 / N, D = 10), "
           "random starts of the crawl's seed, t = 100; one sweep per N (the foot count is one value per "
           "sweep), `many-feet-N<N>/`.\n\n| N | runs | failed | crawl / bounce (stable) | speed | mean p |\n"
           "|---|---|---|---|---|---|\n";
    for (const int N : Ns) {
      const std::string folder = "many-feet-N" + std::to_string(N);
      std::vector<std::string> sets = {"feet=" + std::to_string(N), "spacing=" + exact_text(10.0 / N),
                                       "kp=" + exact_text(10.0 / N)};
      if (quick_) sets.push_back("sweep.initial_states=1");
      const Grid g = sweep(folder, "many-feet", sets);
      std::vector<const RunMeasures*> c;
      for (const RunMeasures& m : g.o.runs) c.push_back(&m);
      const int crawl = count(c, [](const RunMeasures& m) { return stable(m) && m.gait == Gait::crawl; });
      const int bounce = count(c, [](const RunMeasures& m) { return stable(m) && m.gait == Gait::bounce; });
      md_ << "| " << N << " | " << c.size() << " | "
          << st_.frac(count(c, [](const RunMeasures& m) { return !stable(m); }), int(c.size())) << " | "
          << crawl << " / " << bounce << " | "
          << st_.mean(of(c, stable, [](const RunMeasures& m) { return m.mean_speed; })) << " | "
          << st_.mean(of(c, stable, [](const RunMeasures& m) { return m.mean_p; })) << " |\n";
    }
    md_ << "\n";
  }
};

}  // namespace

std::string reproduce_beyond(const std::filesystem::path& dir, bool quick, int threads, double level) {
  return Beyond(dir, quick, threads, level).run();
}

}  // namespace podia
