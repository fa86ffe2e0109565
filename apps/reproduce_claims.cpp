#include "apps/reproduce_claims.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "analysis/cells.hpp"
#include "analysis/claims.hpp"
#include "apps/report_text.hpp"

namespace podia {
namespace {

using Est = analysis::Estimate;
using Groups = std::vector<std::vector<double>>;
using analysis::Failure;
using analysis::Gait;
using analysis::RunMeasures;
using report::num;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool stable(const RunMeasures& m) { return m.failure == Failure::none; }
Est exact(double v, int n = 1) { return Est{v, v, v, n, true}; }
std::string interval(const Est& e) {
  return num(e.value) + (e.exact ? "" : " [" + num(e.lo) + ", " + num(e.hi) + "]");
}
std::string of(int k, int n) { return std::to_string(k) + " of " + std::to_string(n); }
double cv(std::span<const double> v) { return analysis::stddev(v) / std::abs(analysis::mean(v)); }
double diff_means(const Groups& g) { return analysis::mean(g[0]) - analysis::mean(g[1]); }
double mean_of(const Groups& g) { return analysis::mean(g[0]); }
auto is(Gait g) {
  return [g](const RunMeasures& m) { return m.gait == g; };
}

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

// ---- single runs ------------------------------------------------------------------------

void measure_stand(const StudyResults& R, ClaimBook& B) {
  const StandOutcome& so = R.stand;
  const auto& c = so.cycles;
  std::vector<double> ratio;
  for (std::size_t i = 1; i < c.size(); ++i) ratio.push_back(c[i].extension / c[i].contraction - 1);
  if (ratio.empty())
    B.put("stand.extension_slower", exact(kNan, 0), "no complete cycle: " + so.note);
  else
    B.put("stand.extension_slower", exact(analysis::mean(ratio)),
          "T_ext " + num(c.back().extension, 4) + ", T_con " + num(c.back().contraction, 4) + " (mg " +
              num(so.mg) + ", gamma " + num(so.gamma) + ", F_max " + num(so.fmax) + "; " +
              std::to_string(ratio.size()) + " cycles after the first)");
}

void measure_walker(const StudyResults& R, ClaimBook& B) {
  const SimulateResult& w = R.run("walker2").result;
  const RunMeasures wm = R.run("walker2").verdict;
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
  B.put("walker.antiphase", exact(share),
        std::to_string(alt) + " of " + std::to_string(who.size() ? who.size() - 1 : 0) +
            " consecutive detachments alternate; x(" + num(t) + ") = " + num(x, 4));
  B.put("podia.walker_speed", exact(x / t), "x(" + num(t) + ") / " + num(t) + " = " + num(x / t));
  const double stride = d0.size() > 1 ? (d0.back() - d0.front()) / double(d0.size() - 1) : kNan;
  B.put("podia.walker_stride", exact(stride), "stride period " + num(stride));
}

/// Mean |F_a| per foot over [50, 100] from the samples (columns t, x, y, beta, W, theta, l, fa).
double mean_force(const SimulateResult& r) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < r.rows(); ++i) {
    const double* row = &r.samples[i * r.columns()];
    if (row[0] < 50) continue;
    for (int f = 0; f < r.feet; ++f) s += std::abs(row[5 + 2 * r.feet + f]), ++n;
  }
  return n ? s / n : kNan;
}

/// {samples in [50, 100] with a cluster (angles sorted, a new cluster where the gap exceeds
/// pi/50) of >= 2 feet that is not a block of consecutive feet, samples}.
std::pair<int, int> non_block_share(const SimulateResult& r) {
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
      for (std::size_t k = s; k <= e; ++k) lo = std::min(lo, th[k].second), hi = std::max(hi, th[k].second);
      any = any || (e > s && hi - lo != int(e - s));
      s = e + 1;
    }
    hit += any;
    ++n;
  }
  return {hit, n};
}

void measure_crawl_bounce_runs(const StudyResults& R, ClaimBook& B) {
  const RunMeasures crawl = R.run("crawl").verdict, bounce = R.run("bounce").verdict;
  B.put("fig4.crawl_start", exact(crawl.gait == Gait::crawl ? 1 : 0),
        std::string(analysis::to_string(crawl.gait)) + ", p = " + num(crawl.mean_p) + ", speed " +
            num(crawl.mean_speed) + ", std y " + num(crawl.y_std));
  B.put("fig4.bounce_start", exact(bounce.gait == Gait::bounce ? 1 : 0),
        std::string(analysis::to_string(bounce.gait)) + ", p = " + num(bounce.mean_p) + ", peak share " +
            num(bounce.peak_share) + " at f = " + num(bounce.frequency));
  const double fc = mean_force(R.run("crawl").result), fb = mean_force(R.run("bounce").result);
  B.put("fig4.crawl_forces_weaker", exact(fb / fc - 1),
        "mean |F_a| per foot: crawl " + num(fc) + ", bounce " + num(fb) + "; per unit of F_max " + num(fc) +
            " vs " + num(fb / 1.35) + " (the difference is F_max's)");
  const auto [hb, nb] = non_block_share(R.run("bounce").result);
  const auto [hc, nc] = non_block_share(R.run("crawl").result);
  B.put("fig4.clusters_not_adjacent", exact(nb ? double(hb) / nb : kNan),
        std::to_string(hb) + " of " + std::to_string(nb) + " samples (crawl: " + std::to_string(hc) + " of " +
            std::to_string(nc) + ")");
}

void measure_terrain(const StudyResults& R, ClaimBook& B) {
  const RunMeasures crawl = R.run("crawl").verdict;
  double worst = -1e300, best = 1e300;
  for (const char* t : {"wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow"}) {
    const RunMeasures m = R.run(t).verdict;
    const bool ok = stable(m) && m.mean_speed > 0;
    std::string id = std::string("terrain.") + t;
    std::replace(id.begin(), id.end(), '-', '_');
    B.put(id, exact(ok ? 1 : 0),
          std::string(analysis::to_string(m.gait)) + ", speed " + num(m.mean_speed) + " (flat " +
              num(crawl.mean_speed) + ")");
    const double slow = 1 - m.mean_speed / crawl.mean_speed;
    worst = std::max(worst, slow);
    best = std::min(best, slow);
  }
  B.put(
      "podia.terrain_slowdown", Est{worst, best, worst, 4, false},
      "slowdowns range " + num(100 * best, 2) + "-" + num(100 * worst, 2) + "% (the interval is the range)");
}

// ---- the random starts ------------------------------------------------------------------

void measure_starts(const StudyResults& S, ClaimBook& B) {
  const double L = B.level();
  const Runs R{S.sweep("starts")};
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
  B.put("fig4.crawl_typical", analysis::wilson(c1, n1, L),
        of(c1, n1) + " crawl (" + of(b1, n1) + " bounce, " + of(n1 - c1 - b1, n1) + " fail)");
  B.put("fig4.bounce_typical", analysis::wilson(b2, n2, L),
        of(b2, n2) + " bounce (" + of(c2, n2) + " crawl, " + of(n2 - c2 - b2, n2) + " fail)");
  B.put("podia.bounce_share_1", analysis::wilson(b1, m1, L), of(b1, m1) + " bounce at F_max = 1");
  B.put("podia.bounce_share_135", analysis::wilson(b2, m2, L), of(b2, m2) + " bounce at F_max = 1.35");
  auto field = [&](double f, Gait g, double RunMeasures::*p) {
    return R.values(at_gait(f, g), [p](const RunMeasures& m) { return m.*p; });
  };
  for (const auto& [id, f, g, what] : {std::tuple{"fig5b.crawl_p", 1.0, Gait::crawl, " crawls "},
                                       {"fig5b.bounce_p", 1.35, Gait::bounce, " bounces "}}) {
    const auto v = field(f, g, &RunMeasures::mean_p);
    const Est e = B.boot(id, {v}, mean_of);
    B.put(id, e, "mean p of " + std::to_string(v.size()) + what + interval(e));
  }
  auto compare = [&](const std::string& id, double fb, double fc, double RunMeasures::*p, const char* what) {
    const auto vb = field(fb, Gait::bounce, p), vc = field(fc, Gait::crawl, p);
    const Est e = B.boot(id, {vb, vc}, diff_means);
    B.put(id, e,
          std::string(what) + ": bounces " + num(analysis::mean(vb)) + " (" + std::to_string(vb.size()) +
              ") vs crawls " + num(analysis::mean(vc)) + " (" + std::to_string(vc.size()) + ")");
  };
  compare("fig5a.bounce_frequency", 1.35, 1.35, &RunMeasures::peak_share, "peak share");
  compare("fig5a.bounce_amplitude", 1.35, 1.35, &RunMeasures::y_std, "std y");
  compare("speed.bounce_faster", 1.35, 1.35, &RunMeasures::mean_speed, "speed at F_max = 1.35");
  compare("speed.bounce_faster_across", 1.35, 1.0, &RunMeasures::mean_speed,
          "speed, bounce 1.35 vs crawl 1.0");
  compare("fig10.bounce_costs_more", 1.35, 1.35, &RunMeasures::cost_of_locomotion, "cost at F_max = 1.35");
  const RunMeasures crawl = S.run("crawl").verdict, bounce = S.run("bounce").verdict;
  const auto vc = field(1.0, Gait::crawl, &RunMeasures::mean_stroke),
             vb = field(1.35, Gait::bounce, &RunMeasures::mean_stroke);
  const Est e = B.boot("stroke.crawl_longer", {vc, vb},
                       [](const Groups& g) { return analysis::mean(g[0]) / analysis::mean(g[1]) - 1; });
  B.put("stroke.crawl_longer", e,
        "mean stroke: crawls at 1.0 " + num(analysis::mean(vc)) + ", bounces at 1.35 " +
            num(analysis::mean(vb)) + "; the paper's start: " + num(crawl.mean_stroke) + " / " +
            num(bounce.mean_stroke) + " - 1 = " + num(crawl.mean_stroke / bounce.mean_stroke - 1));
}

// ---- robustness -------------------------------------------------------------------------

auto noisy_stable(const Runs& R) {
  return [&R](std::size_t r, const RunMeasures& m) { return R.a(r) > 1e-9 && stable(m); };
}

void measure_failure_rise(const std::string& fig, const SweepOutcome& o, ClaimBook& B) {
  const Runs R{o};
  const auto [kh, nh] = R.count([&](std::size_t r, const RunMeasures&) { return R.a(r) >= 0.4 - 1e-9; },
                                [](const RunMeasures& m) { return !stable(m); });
  const auto [kl, nl] =
      R.count([&](std::size_t r, const RunMeasures&) { return std::abs(R.a(r) - 0.1) < 1e-9; },
              [](const RunMeasures& m) { return !stable(m); });
  std::vector<double> w;
  std::vector<int> k, n;
  std::string per;
  for (std::size_t c = 0; c < o.cells.size(); ++c) {
    const double lev = o.axes[0].values[c];
    const int fails = int(std::lround(o.cells[c].fail_fraction * o.cells[c].runs));
    per += (per.empty() ? "" : ", ") + std::to_string(fails);
    if (lev <= 1e-9) continue;
    w.push_back(lev);
    k.push_back(fails);
    n.push_back(o.cells[c].runs);
  }
  B.put(fig + ".failure_rises", analysis::newcombe(kh, nh, kl, nl, B.level()),
        std::to_string(kh) + "/" + std::to_string(nh) + " fail at >= 0.4 vs " + std::to_string(kl) + "/" +
            std::to_string(nl) + " at 0.1; failures per level " + per + " of " + std::to_string(R.K()) +
            "; trend p = " + num(analysis::trend_p_value(w, k, n), 2));
}

void measure_robust_crawl(const StudyResults& S, ClaimBook& B) {
  const SweepOutcome &ric = S.sweep("robust-ic"), &rfm = S.sweep("robust-fmax");
  measure_failure_rise("fig7", ric, B);
  measure_failure_rise("fig8", rfm, B);
  const Runs I{ric}, F{rfm};
  const auto x = I.values(noisy_stable(I), [](const RunMeasures& m) { return m.x_displacement; });
  const auto y = I.values(noisy_stable(I), [](const RunMeasures& m) { return m.mean_height; });
  auto cv_of = [](const Groups& g) { return cv(g[0]); };
  const Est ex = B.boot("fig7.tight_x", {x}, cv_of), ey = B.boot("fig7.tight_y", {y}, cv_of);
  B.put("fig7.tight_x", ex,
        "x-displacement " + num(analysis::mean(x)) + " +- " + num(analysis::stddev(x)) + " over " +
            std::to_string(x.size()) + " stable runs");
  B.put("fig7.tight_y", ey,
        "mean height " + num(analysis::mean(y)) + " +- " + num(analysis::stddev(y)) + " over " +
            std::to_string(y.size()) + " stable runs");
  const auto [kf, nf] = I.count([&I](std::size_t r, const RunMeasures&) { return I.a(r) > 1e-9; },
                                [](const RunMeasures& m) { return !stable(m); });
  B.put("podia.robust_ic_rare", analysis::wilson(kf, nf, B.level()),
        std::to_string(kf) + " of " + std::to_string(nf) + " runs at noise > 0 fail");
  auto sd_ratio = [](const Groups& g) { return analysis::stddev(g[0]) / analysis::stddev(g[1]); };
  for (const auto& [id, p] :
       {std::pair<std::string, double RunMeasures::*>{"fig8.wider_x", &RunMeasures::x_displacement},
        {"fig8.wider_p", &RunMeasures::mean_p}}) {
    const auto vf = F.values(noisy_stable(F), [p](const RunMeasures& m) { return m.*p; });
    const auto vi = I.values(noisy_stable(I), [p](const RunMeasures& m) { return m.*p; });
    const Est e = B.boot(id, {vf, vi}, sd_ratio);
    B.put(id, e,
          "std " + num(analysis::stddev(vf)) + " (F_max noise, " + std::to_string(vf.size()) + " runs) vs " +
              num(analysis::stddev(vi)) + " (initial-angle noise, " + std::to_string(vi.size()) + ")");
  }
}

void measure_robust_bounce(const StudyResults& S, ClaimBook& B) {
  for (const auto& [kind, folder] :
       {std::pair<std::string, const char*>{"ic", "robust-ic-bounce"}, {"fmax", "robust-fmax-bounce"}}) {
    const Runs R{S.sweep(folder)};
    const auto [kw, nw] = R.count(
        [&](std::size_t r, const RunMeasures&) { return std::abs(R.a(r) - 0.1) < 1e-9; }, is(Gait::bounce));
    B.put("bounce.robust_weak_" + kind, analysis::wilson(kw, nw, B.level()),
          std::to_string(kw) + " of " + std::to_string(nw) + " bounce at noise 0.1");
    const auto [ks, ns] =
        R.count([&](std::size_t r, const RunMeasures& m) { return R.a(r) >= 0.3 - 1e-9 && stable(m); },
                is(Gait::bounce));
    B.put("bounce.lost_strong_" + kind, analysis::wilson(ks, ns, B.level()),
          std::to_string(ks) + " of " + std::to_string(ns) + " stable runs bounce at noise >= 0.3");
  }
}

void measure_substrate(const StudyResults& S, ClaimBook& B) {
  int kw = 0, nw = 0, ks = 0, ns = 0;
  std::string seen;
  for (const char* wl : {"1.0", "5.0"}) {
    const SweepOutcome& o = S.sweep(std::string("substrate-bounce-") + (wl[0] == '1' ? "fine" : "long"));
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
  B.put("bounce.robust_weak_substrate", exact(nw ? double(kw) / nw : kNan, nw),
        std::to_string(kw) + " of " + std::to_string(nw) + " bounce (" + seen + ")");
  B.put("bounce.lost_strong_substrate", exact(ns ? double(ks) / ns : kNan, ns),
        std::to_string(ks) + " of " + std::to_string(ns) + " stable runs bounce");
}

// ---- the phase planes -------------------------------------------------------------------

/// A bootstrap of a plane's limits: each cell's runs resampled, its cells and limits recomputed.
Est limits_boot(const ClaimBook& B, const std::string& id, const SweepOutcome& o,
                const std::function<double(const analysis::Limits&)>& stat) {
  const Runs R{o};
  const std::size_t K = R.K();
  Est e;
  e.value = stat(o.limits.value());
  e.n = int(o.runs.size());
  analysis::SplitMix64 rng{claim_seed(id)};
  std::vector<analysis::CellStats> cells(o.cells.size());
  std::vector<RunMeasures> pick(K);
  std::vector<double> reps;
  const int reps_wanted = std::max(100, B.replicates() / 4);
  for (int b = 0; b < reps_wanted; ++b) {
    for (std::size_t c = 0; c < o.cells.size(); ++c) {
      for (auto& m : pick) m = o.runs[c * K + rng.below(K)];
      cells[c] = analysis::cell_stats(pick);
    }
    const double s = stat(analysis::stability_limits(o.axes[0].values, o.axes[1].values, cells));
    if (std::isfinite(s)) reps.push_back(s);
  }
  if (reps.size() < 10 || !std::isfinite(e.value)) return Est{e.value, -INFINITY, INFINITY, e.n};
  std::sort(reps.begin(), reps.end());
  const double tail = (1 - B.level()) / 2;
  e.lo = std::min(e.value, reps[std::size_t(tail * double(reps.size() - 1))]);
  e.hi = std::max(e.value, reps[std::size_t((1 - tail) * double(reps.size() - 1))]);
  return e;
}

double share_rows(const std::vector<double>& v) {
  int k = 0;
  for (double x : v) k += std::isfinite(x);
  return v.empty() ? kNan : double(k) / double(v.size());
}

/// Crawl, then bounce: per row (axis a), the mean b of bounces minus that of crawls, over the
/// stable runs below the row's upper limit.
void crawl_then_bounce(ClaimBook& B, const std::string& id, const SweepOutcome& o) {
  const Runs R{o};
  const auto& up = o.limits->upper.value;
  Groups groups;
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
    B.put(id, Est{kNan, kNan, kNan, 0}, "no row with both crawls and bounces");
    return;
  }
  auto stat = [](const Groups& g) {
    double s = 0;
    for (std::size_t i = 0; i < g.size(); i += 2) s += analysis::mean(g[i]) - analysis::mean(g[i + 1]);
    return s / double(g.size() / 2);
  };
  const Est e = B.boot(id, groups, stat);
  B.put(id, e,
        "mean F_max of bounces minus crawls, averaged over " + std::to_string(groups.size() / 2) +
            " rows: " + interval(e));
}

/// The bounce share of stable runs where `first` holds of the coordinate on `axis`, minus
/// where `second` holds (Newcombe).
void bounce_share_diff(ClaimBook& B, const std::string& id, const SweepOutcome& o, int axis,
                       const std::function<bool(double)>& first, const std::function<bool(double)>& second,
                       const std::string& names) {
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
  B.put(id, analysis::newcombe(k1, n1, k2, n2, B.level()),
        names + ": " + std::to_string(k1) + "/" + std::to_string(n1) + " vs " + std::to_string(k2) + "/" +
            std::to_string(n2) + " stable runs bounce (failed, excluded: " + std::to_string(f1) + "/" +
            std::to_string(t1) + " and " + std::to_string(f2) + "/" + std::to_string(t2) + ")");
}

void measure_plane_mg_fmax(const StudyResults& S, ClaimBook& B) {
  const SweepOutcome& pa = S.sweep("phase-mg-fmax");
  const Runs R{pa};
  const double fmin = pa.axes[1].values.front();
  const auto [kf, nf] =
      R.count([&](std::size_t r, const RunMeasures&) { return std::abs(R.b(r) - fmin) < 1e-9; },
              [](const RunMeasures& m) { return !stable(m); });
  B.put("fig9a.weak_unstable", analysis::wilson(kf, nf, B.level()),
        std::to_string(kf) + " of " + std::to_string(nf) + " runs fail at F_max = " + num(fmin));
  std::string rows;
  for (double v : pa.limits.value().upper.value) rows += (rows.empty() ? "" : ", ") + num(v, 2);
  B.put("fig9a.strong_unstable",
        limits_boot(B, "fig9a.strong_unstable", pa,
                    [](const analysis::Limits& l) { return share_rows(l.upper.value); }),
        "upper limit per mg row: " + rows);
  crawl_then_bounce(B, "fig9a.crawl_then_bounce", pa);
  bounce_share_diff(
      B, "fig9a.bounce_min_weight", pa, 0, [](double mg) { return mg >= 1.5 - 1e-9; },
      [](double mg) { return mg <= 0.75 + 1e-9; }, "mg >= 1.5 vs mg <= 0.75");
  const auto [kt, nt] = R.count([](std::size_t, const RunMeasures& m) { return stable(m); },
                                [](const RunMeasures& m) { return m.mean_p >= 0.5 && m.mean_p < 0.9; });
  B.put("fig9a.abrupt_jump", analysis::wilson(kt, nt, B.level()),
        std::to_string(kt) + " of " + std::to_string(nt) + " stable runs have p in [0.5, 0.9)");
}

/// The t interval of the slope of one boundary kind's column estimates, over mg in [lo, hi).
Est boundary_slope(const BoundaryResult& bd, double level, const std::string& kind, double lo, double hi,
                   std::string& text) {
  std::vector<double> x, y;
  for (const BoundaryFit& f : bd.fits)
    if (f.kind == kind)
      for (std::size_t i = 0; i < f.curve.along.size(); ++i)
        if (std::isfinite(f.curve.value[i]) && f.curve.along[i] >= lo && f.curve.along[i] < hi)
          x.push_back(f.curve.along[i]), y.push_back(f.curve.value[i]);
  Est e = analysis::regression_slope(x, y, level);
  text = "podia boundary (boundary-mg-fmax/boundary.csv): " + kind + " limit at " + std::to_string(x.size()) +
         " mg columns" + (x.empty() ? "" : " in " + num(x.front(), 3) + " .. " + num(x.back(), 3)) +
         ", slope " + interval(e) + " (" + std::to_string(bd.runs) + " runs)";
  e.n = int(bd.runs);
  return e;
}

void measure_boundary(const StudyResults& S, ClaimBook& B) {
  std::string ut;
  const Est us = boundary_slope(S.boundary, B.level(), "upper", -1e300, 1e300, ut);
  B.put("fig9a.upper_slope", us, ut);
  B.put("podia.upper_slope", us, ut);
  for (const bool light : {true, false}) {
    std::string t;
    const Est e =
        boundary_slope(S.boundary, B.level(), "lower", light ? -1e300 : 1.75, light ? 1.75 : 1e300, t);
    B.put(light ? "fig9a.lower_rises_light" : "fig9a.lower_flat_heavy", e, t);
  }
}

void measure_plane_gamma_fmax(const StudyResults& S, ClaimBook& B) {
  const SweepOutcome& pb = S.sweep("phase-gamma-fmax");
  const Est e = limits_boot(B, "fig9b.bounded", pb, [](const analysis::Limits& l) {
    int k = 0;
    for (std::size_t i = 0; i < l.lower.value.size(); ++i)
      k += std::isfinite(l.lower.value[i]) && std::isfinite(l.upper.value[i]);
    return l.lower.value.empty() ? kNan : double(k) / double(l.lower.value.size());
  });
  const auto& lm = pb.limits.value();
  std::string s;
  for (std::size_t i = 0; i < lm.lower.value.size(); ++i)
    s += (s.empty() ? "" : ", ") + num(lm.lower.value[i], 2) + "-" + num(lm.upper.value[i], 2);
  B.put("fig9b.bounded", e, "stable F_max band per gamma row: " + s);
  crawl_then_bounce(B, "fig9b.crawl_then_bounce", pb);
  bounce_share_diff(
      B, "fig9b.gamma_brings_crawl_back", pb, 0, [](double g) { return g <= 40 + 1e-9; },
      [](double g) { return g >= 70 - 1e-9; }, "gamma <= 40 vs gamma >= 70");
}

void measure_plane_gamma_mg(const StudyResults& S, ClaimBook& B) {
  const SweepOutcome& pc = S.sweep("phase-gamma-mg");
  bounce_share_diff(
      B, "fig9c.gamma_shrinks_bounce", pc, 0, [](double g) { return g <= 40 + 1e-9; },
      [](double g) { return g >= 70 - 1e-9; }, "gamma <= 40 vs gamma >= 70");
  bounce_share_diff(
      B, "fig9c.light_bounce_heavy_crawl", pc, 1, [](double mg) { return mg <= 1.5 + 1e-9; },
      [](double mg) { return mg >= 2 - 1e-9; }, "mg <= 1.5 vs mg >= 2");
}

void measure_cost(const StudyResults& S, ClaimBook& B) {
  std::vector<double> p, cost;
  for (const char* plane : {"phase-mg-fmax", "phase-gamma-fmax", "phase-gamma-mg"})
    for (const RunMeasures& m : S.sweep(plane).runs)
      if (stable(m) && std::isfinite(m.mean_p) && std::isfinite(m.cost_of_locomotion)) {
        p.push_back(m.mean_p);
        cost.push_back(m.cost_of_locomotion);
      }
  std::vector<double> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0.0);
  const Est e = B.boot("fig10.cost_correlates_p", {idx}, [&](const Groups& g) {
    std::vector<double> a, b;
    for (double i : g[0]) a.push_back(p[std::size_t(i)]), b.push_back(cost[std::size_t(i)]);
    return analysis::spearman(a, b);
  });
  B.put("fig10.cost_correlates_p", e,
        "Spearman rho " + interval(e) + " over " + std::to_string(p.size()) + " stable runs");
}

}  // namespace

std::uint64_t claim_seed(std::string_view id) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : id) h = (h ^ std::uint64_t(static_cast<unsigned char>(c))) * 1099511628211ULL;
  return h;
}

void ClaimBook::put(const std::string& id, const analysis::Estimate& e, std::string text) {
  if (!analysis::find_claim(id)) throw std::logic_error("reproduce: no claim '" + id + "' in the table");
  if (allowed_ && std::find(allowed_->begin(), allowed_->end(), id) == allowed_->end())
    throw std::logic_error("reproduce: claim '" + id + "' is not in its group's list");
  out_[id] = {e, std::move(text)};
}

analysis::Estimate ClaimBook::boot(
    const std::string& id, const std::vector<std::vector<double>>& groups,
    const std::function<double(const std::vector<std::vector<double>>&)>& stat) const {
  return analysis::bootstrap(groups, stat, Z_.level, Z_.replicates, claim_seed(id));
}

const std::vector<ClaimGroup>& claim_groups() {
  static const std::vector<ClaimGroup> groups = {
      {"the standing foot", {"stand"}, {"stand.extension_slower"}, measure_stand},
      {"the walker",
       {"walker2"},
       {"walker.antiphase", "podia.walker_speed", "podia.walker_stride"},
       measure_walker},
      {"crawl and bounce at the paper's start",
       {"crawl", "bounce"},
       {"fig4.crawl_start", "fig4.bounce_start", "fig4.crawl_forces_weaker", "fig4.clusters_not_adjacent"},
       measure_crawl_bounce_runs},
      {"terrain",
       {"crawl", "wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow"},
       {"terrain.wavy_fine", "terrain.wavy_long", "terrain.stairs_wide", "terrain.stairs_narrow",
        "podia.terrain_slowdown"},
       measure_terrain},
      {"random starts",
       {"starts", "crawl", "bounce"},
       {"fig4.crawl_typical", "fig4.bounce_typical", "podia.bounce_share_1", "podia.bounce_share_135",
        "fig5b.crawl_p", "fig5b.bounce_p", "fig5a.bounce_frequency", "fig5a.bounce_amplitude",
        "speed.bounce_faster", "speed.bounce_faster_across", "fig10.bounce_costs_more",
        "stroke.crawl_longer"},
       measure_starts},
      {"the crawl's robustness",
       {"robust-ic", "robust-fmax"},
       {"fig7.failure_rises", "fig8.failure_rises", "fig7.tight_x", "fig7.tight_y", "podia.robust_ic_rare",
        "fig8.wider_x", "fig8.wider_p"},
       measure_robust_crawl},
      {"the bounce's robustness to noise",
       {"robust-ic-bounce", "robust-fmax-bounce"},
       {"bounce.robust_weak_ic", "bounce.lost_strong_ic", "bounce.robust_weak_fmax",
        "bounce.lost_strong_fmax"},
       measure_robust_bounce},
      {"the bounce's robustness to the substrate",
       {"substrate-bounce-fine", "substrate-bounce-long"},
       {"bounce.robust_weak_substrate", "bounce.lost_strong_substrate"},
       measure_substrate},
      {"the (mg, F_max) plane",
       {"phase-mg-fmax"},
       {"fig9a.weak_unstable", "fig9a.strong_unstable", "fig9a.crawl_then_bounce", "fig9a.bounce_min_weight",
        "fig9a.abrupt_jump"},
       measure_plane_mg_fmax},
      {"the (mg, F_max) limits",
       {"boundary-mg-fmax"},
       {"fig9a.upper_slope", "podia.upper_slope", "fig9a.lower_rises_light", "fig9a.lower_flat_heavy"},
       measure_boundary},
      {"the (gamma, F_max) plane",
       {"phase-gamma-fmax"},
       {"fig9b.bounded", "fig9b.crawl_then_bounce", "fig9b.gamma_brings_crawl_back"},
       measure_plane_gamma_fmax},
      {"the (gamma, mg) plane",
       {"phase-gamma-mg"},
       {"fig9c.gamma_shrinks_bounce", "fig9c.light_bounce_heavy_crawl"},
       measure_plane_gamma_mg},
      {"cost",
       {"phase-mg-fmax", "phase-gamma-fmax", "phase-gamma-mg"},
       {"fig10.cost_correlates_p"},
       measure_cost},
  };
  return groups;
}

Measurements measure_claims(const StudyResults& R, const ReproduceSizes& Z) {
  Measurements got;
  ClaimBook book(Z, got);
  for (const ClaimGroup& g : claim_groups()) {
    for (std::string_view study : g.reads)
      if (!R.runs.count(std::string(study)) && !R.sweeps.count(std::string(study)) && study != "stand" &&
          study != "boundary-mg-fmax")
        throw std::logic_error("reproduce: group '" + std::string(g.name) + "' reads no study '" +
                               std::string(study) + "'");
    book.open(g.claims);
    g.measure(R, book);
    for (std::string_view id : g.claims)
      if (!got.count(std::string(id)))
        throw std::logic_error("reproduce: group '" + std::string(g.name) + "' did not measure '" +
                               std::string(id) + "'");
  }
  for (const analysis::ClaimSpec& c : analysis::claims())  // a testable claim that no group measures
    if (c.why_not.empty() && !got.count(std::string(c.id)))
      throw std::logic_error("reproduce: no group measures '" + std::string(c.id) + "'");
  return got;
}

}  // namespace podia
