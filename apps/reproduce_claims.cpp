#include "apps/reproduce_claims.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "analysis/cells.hpp"
#include "analysis/claims.hpp"
#include "analysis/order.hpp"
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
  B.put("crawl.paper_start", exact(crawl.gait == Gait::crawl ? 1 : 0),
        std::string(analysis::to_string(crawl.gait)) + ", p = " + num(crawl.mean_p) + ", speed " +
            num(crawl.mean_speed) + ", std y " + num(crawl.y_std));
  B.put("bounce.paper_start", exact(bounce.gait == Gait::bounce ? 1 : 0),
        std::string(analysis::to_string(bounce.gait)) + ", p = " + num(bounce.mean_p) + ", peak share " +
            num(bounce.peak_share) + " at f = " + num(bounce.frequency));
  const double fc = mean_force(R.run("crawl").result), fb = mean_force(R.run("bounce").result);
  B.put("crawl.forces_weaker", exact(fb / fc - 1),
        "mean |F_a| per foot: crawl " + num(fc) + ", bounce " + num(fb) + "; per unit of F_max " + num(fc) +
            " vs " + num(fb / 1.35) + " (the difference is F_max's)");
  const auto [hb, nb] = non_block_share(R.run("bounce").result);
  const auto [hc, nc] = non_block_share(R.run("crawl").result);
  B.put("coordination.not_adjacent", exact(nb ? double(hb) / nb : kNan),
        std::to_string(hb) + " of " + std::to_string(nb) + " samples (crawl: " + std::to_string(hc) + " of " +
            std::to_string(nc) + ")");
}

/// p from the sample rows with t in [from, to): the mean over samples of the order parameter of
/// the feet's angles (the finite ones).
double p_between(const SimulateResult& r, double from, double to) {
  double s = 0;
  int n = 0;
  std::vector<double> th;
  for (std::size_t i = 0; i < r.rows(); ++i) {
    const double* row = &r.samples[i * r.columns()];
    if (row[0] < from || row[0] >= to) continue;
    th.clear();
    for (int f = 0; f < r.feet; ++f)
      if (std::isfinite(row[5 + f])) th.push_back(row[5 + f]);
    const double p = analysis::order_parameter(th);
    if (std::isfinite(p)) s += p, ++n;
  }
  return n ? s / n : kNan;
}

/// Emergence: p late against p early, for the bounce at the paper's start (the crawl's p by
/// window beside it).
void measure_emergence(const StudyResults& R, ClaimBook& B) {
  const SimulateResult &b = R.run("bounce").result, &c = R.run("crawl").result;
  const double b0 = p_between(b, 0, 10), b1 = p_between(b, 80, 100.0001);
  std::string crawl;
  for (const auto& [from, to] :
       {std::pair{0.0, 10.0}, {10.0, 30.0}, {30.0, 50.0}, {50.0, 80.0}, {80.0, 100.0001}})
    crawl += (crawl.empty() ? "" : ", ") + num(from, 3) + "-" + num(std::min(to, 100.0), 3) + ": " +
             num(p_between(c, from, to));
  B.put("coordination.emerges", exact(b1 - b0),
        "bounce start: p over [0, 10) " + num(b0) + ", over [80, 100] " + num(b1) +
            "; the crawl's p by window " + crawl);
}

/// Attachment durations (attach to the same foot's next detach) of the crawl at the paper's
/// start, attached at t >= 50: their coefficient of variation.
void measure_durations(const StudyResults& R, ClaimBook& B) {
  const SimulateResult& c = R.run("crawl").result;
  std::vector<double> since(std::size_t(c.feet), kNan), d;
  for (const EventRecord& e : c.events) {
    const std::size_t f = std::size_t(e.foot);
    if (e.kind == EventKind::attach) since[f] = e.t;
    if (e.kind == EventKind::detach) {
      if (std::isfinite(since[f]) && since[f] >= 50) d.push_back(e.t - since[f]);
      since[f] = kNan;
    }
  }
  std::sort(d.begin(), d.end());
  const double cvd = d.size() > 1 ? cv(d) : kNan;
  B.put("attachment.durations_emerge", exact(cvd, int(d.size())),
        std::to_string(d.size()) + " attachments, durations " +
            (d.empty() ? std::string("-") : num(d.front()) + " .. " + num(d.back())) + ", mean " +
            num(d.empty() ? kNan : analysis::mean(d)) + ", CV " + num(cvd));
}

/// The walker's bobbing: the std of y over t > 25.
void measure_walker_bobs(const StudyResults& R, ClaimBook& B) {
  const SimulateResult& w = R.run("walker2").result;
  std::vector<double> y;
  for (std::size_t i = 0; i < w.rows(); ++i) {
    const double* row = &w.samples[i * w.columns()];
    if (row[0] > 25) y.push_back(row[2]);
  }
  const double sd = y.size() > 1 ? analysis::stddev(y) : kNan;
  B.put("walker.bobs", exact(sd),
        "std of y over t > 25: " + num(sd) + " (mean y " + num(y.empty() ? kNan : analysis::mean(y)) +
            "), x(" + num(w.final.t) + ") = " + num(w.final.body.x, 4));
}

double correlation(const std::vector<double>& a, const std::vector<double>& c) {
  if (a.size() < 3) return kNan;
  const double ma = analysis::mean(a), mc = analysis::mean(c);
  double sac = 0, saa = 0, scc = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sac += (a[i] - ma) * (c[i] - mc), saa += (a[i] - ma) * (a[i] - ma), scc += (c[i] - mc) * (c[i] - mc);
  return saa > 0 && scc > 0 ? sac / std::sqrt(saa * scc) : kNan;
}

/// The bounce's two clusters in anti-phase: the feet split by the sign of the correlation of
/// their sin(theta) over [50, 100] with foot 1's, and the correlation of the two groups' mean
/// series (-1: anti-phase).
void measure_antiphase_clusters(const StudyResults& R, ClaimBook& B) {
  const SimulateResult& b = R.run("bounce").result;
  const std::size_t N = std::size_t(b.feet);
  std::vector<std::vector<double>> s(N);
  for (std::size_t i = 0; i < b.rows(); ++i) {
    const double* row = &b.samples[i * b.columns()];
    if (row[0] < 50) continue;
    bool ok = true;
    for (std::size_t f = 0; f < N; ++f) ok = ok && std::isfinite(row[5 + f]);
    if (!ok) continue;
    for (std::size_t f = 0; f < N; ++f) s[f].push_back(std::sin(row[5 + f]));
  }
  std::vector<int> group(N);
  std::string names[2];
  for (std::size_t f = 0; f < N; ++f) {
    group[f] = correlation(s[0], s[f]) >= 0 ? 0 : 1;
    names[group[f]] += (names[group[f]].empty() ? "" : " ") + std::to_string(f + 1);
  }
  const std::size_t n = s[0].size();
  std::vector<double> mean[2] = {std::vector<double>(n, 0), std::vector<double>(n, 0)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t f = 0; f < N; ++f) mean[group[f]][i] += s[f][i];
  const double r = names[0].empty() || names[1].empty() ? kNan : correlation(mean[0], mean[1]);
  B.put("bounce.antiphase_clusters", exact(r, int(n)),
        "feet {" + names[0] + "} and {" + names[1] +
            "}: correlation of their mean sin(theta) over [50, 100] " + num(r) + " (-1: anti-phase)");
}

void measure_terrain(const StudyResults& R, ClaimBook& B) {
  const RunMeasures crawl = R.run("crawl").verdict;
  double worst = -1e300, best = 1e300;
  for (const char* t : {"wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow", "stairs-narrow-h0.25"}) {
    const RunMeasures m = R.run(t).verdict;
    const bool ok = stable(m) && m.mean_speed > 0;
    std::string id = std::string("terrain.") + t;
    std::replace(id.begin(), id.end(), '-', '_');
    if (id == "terrain.stairs_narrow_h0.25") id = "terrain.stairs_narrow_text";
    B.put(id, exact(ok ? 1 : 0),
          std::string(analysis::to_string(m.gait)) + ", speed " + num(m.mean_speed) + " (flat " +
              num(crawl.mean_speed) + ")");
    if (id == "terrain.stairs_narrow_text") continue;  // podia.terrain_slowdown: the paper's four grounds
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
  B.put("podia.crawl_typical", analysis::wilson(c1, n1, L),
        of(c1, n1) + " crawl (" + of(b1, n1) + " bounce, " + of(n1 - c1 - b1, n1) + " fail)");
  B.put("podia.bounce_typical", analysis::wilson(b2, n2, L),
        of(b2, n2) + " bounce (" + of(c2, n2) + " crawl, " + of(n2 - c2 - b2, n2) + " fail)");
  B.put("podia.bounce_share_1", analysis::wilson(b1, m1, L), of(b1, m1) + " bounce at F_max = 1");
  B.put("podia.bounce_share_135", analysis::wilson(b2, m2, L), of(b2, m2) + " bounce at F_max = 1.35");
  auto field = [&](double f, Gait g, double RunMeasures::*p) {
    return R.values(at_gait(f, g), [p](const RunMeasures& m) { return m.*p; });
  };
  for (const auto& [id, f, g, what] : {std::tuple{"order.crawl_p", 1.0, Gait::crawl, " crawls "},
                                       {"order.bounce_p", 1.35, Gait::bounce, " bounces "}}) {
    const auto v = field(f, g, &RunMeasures::mean_p);
    const Est e = B.boot(id, {v}, mean_of);
    B.put(id, e, "mean p of " + std::to_string(v.size()) + what + interval(e));
  }
  auto compare = [&](const std::string& id, double fb, double fc, double RunMeasures::*p, const char* what) {
    const auto vb = field(fb, Gait::bounce, p), vc = field(fc, Gait::crawl, p);
    const Est e = B.boot(id, {vb, vc}, diff_means);
    // Cohen's d: the difference over the pooled standard deviation
    const double nb = double(vb.size()), nc = double(vc.size());
    const double sp = nb > 1 && nc > 1 ? std::sqrt(((nb - 1) * std::pow(analysis::stddev(vb), 2) +
                                                    (nc - 1) * std::pow(analysis::stddev(vc), 2)) /
                                                   (nb + nc - 2))
                                       : kNan;
    B.put(id, e,
          std::string(what) + ": bounces " + num(analysis::mean(vb)) + " (" + std::to_string(vb.size()) +
              ") vs crawls " + num(analysis::mean(vc)) + " (" + std::to_string(vc.size()) +
              "), effect size d = " + num(sp > 0 ? (analysis::mean(vb) - analysis::mean(vc)) / sp : kNan));
  };
  compare("spectrum.bounce_frequency", 1.35, 1.35, &RunMeasures::peak_share, "peak share");
  compare("spectrum.bounce_amplitude", 1.35, 1.35, &RunMeasures::y_std, "std y");
  compare("speed.bounce_faster", 1.35, 1.35, &RunMeasures::mean_speed, "speed at F_max = 1.35");
  compare("speed.bounce_faster_across", 1.35, 1.0, &RunMeasures::mean_speed,
          "speed, bounce 1.35 vs crawl 1.0");
  compare("cost.bounce_costs_more", 1.35, 1.35, &RunMeasures::cost_of_locomotion, "cost at F_max = 1.35");
  // the paper's own comparison: the crawl at F_max = 1 against the bounce at 1.35
  compare("spectrum.bounce_frequency_across", 1.35, 1.0, &RunMeasures::peak_share,
          "peak share, bounce 1.35 vs crawl 1.0");
  compare("spectrum.bounce_amplitude_across", 1.35, 1.0, &RunMeasures::y_std,
          "std y, bounce 1.35 vs crawl 1.0");
  compare("cost.bounce_costs_more_across", 1.35, 1.0, &RunMeasures::cost_of_locomotion,
          "cost, bounce 1.35 vs crawl 1.0");
  // and both gaits at F_max = 1
  compare("podia.bounce_speed_at_1", 1.0, 1.0, &RunMeasures::mean_speed, "speed at F_max = 1");
  compare("podia.bounce_frequency_at_1", 1.0, 1.0, &RunMeasures::peak_share, "peak share at F_max = 1");
  compare("podia.bounce_amplitude_at_1", 1.0, 1.0, &RunMeasures::y_std, "std y at F_max = 1");
  compare("podia.bounce_cost_at_1", 1.0, 1.0, &RunMeasures::cost_of_locomotion, "cost at F_max = 1");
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
  measure_failure_rise("robust_ic", ric, B);
  measure_failure_rise("robust_fmax", rfm, B);
  const Runs I{ric}, F{rfm};
  const auto x = I.values(noisy_stable(I), [](const RunMeasures& m) { return m.x_displacement; });
  const auto y = I.values(noisy_stable(I), [](const RunMeasures& m) { return m.mean_height; });
  auto cv_of = [](const Groups& g) { return cv(g[0]); };
  const Est ex = B.boot("robust_ic.tight_x", {x}, cv_of), ey = B.boot("robust_ic.tight_y", {y}, cv_of);
  B.put("robust_ic.tight_x", ex,
        "x-displacement " + num(analysis::mean(x)) + " +- " + num(analysis::stddev(x)) + " over " +
            std::to_string(x.size()) + " stable runs");
  B.put("robust_ic.tight_y", ey,
        "mean height " + num(analysis::mean(y)) + " +- " + num(analysis::stddev(y)) + " over " +
            std::to_string(y.size()) + " stable runs");
  const auto [kf, nf] = I.count([&I](std::size_t r, const RunMeasures&) { return I.a(r) > 1e-9; },
                                [](const RunMeasures& m) { return !stable(m); });
  B.put("podia.robust_ic_rare", analysis::wilson(kf, nf, B.level()),
        std::to_string(kf) + " of " + std::to_string(nf) + " runs at noise > 0 fail");
  auto sd_ratio = [](const Groups& g) { return analysis::stddev(g[0]) / analysis::stddev(g[1]); };
  for (const auto& [id, p] :
       {std::pair<std::string, double RunMeasures::*>{"robust_fmax.wider_x", &RunMeasures::x_displacement},
        {"robust_fmax.wider_p", &RunMeasures::mean_p}}) {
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

/// A bootstrap over the runs of each cell: every replicate resamples each cell's K runs,
/// recomputes the cells and takes `stat` of them. K = 1 (the paper's protocol) gives the value
/// with no spread.
Est cells_boot(const ClaimBook& B, const std::string& id, const SweepOutcome& o, double value,
               const std::function<double(const std::vector<analysis::CellStats>&)>& stat) {
  const Runs R{o};
  const std::size_t K = R.K();
  Est e;
  e.value = value;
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
    const double s = stat(cells);
    if (std::isfinite(s)) reps.push_back(s);
  }
  if (reps.size() < 10 || !std::isfinite(e.value)) return Est{e.value, -INFINITY, INFINITY, e.n};
  std::sort(reps.begin(), reps.end());
  const double tail = (1 - B.level()) / 2;
  e.lo = std::min(e.value, reps[std::size_t(tail * double(reps.size() - 1))]);
  e.hi = std::max(e.value, reps[std::size_t((1 - tail) * double(reps.size() - 1))]);
  return e;
}

/// A bootstrap of a plane's limits (cells_boot of `stat` of the stability limits).
Est limits_boot(const ClaimBook& B, const std::string& id, const SweepOutcome& o,
                const std::function<double(const analysis::Limits&)>& stat) {
  const auto& a = o.axes[0].values;
  const auto& b = o.axes[1].values;
  return cells_boot(B, id, o, stat(o.limits.value()), [&](const std::vector<analysis::CellStats>& cells) {
    return stat(analysis::stability_limits(a, b, cells));
  });
}

double share_rows(const std::vector<double>& v) {
  int k = 0;
  for (double x : v) k += std::isfinite(x);
  return v.empty() ? kNan : double(k) / double(v.size());
}

// ---- per-row statistics: the phase maps read as the paper reads them, row by row ----------

/// One value per row of a plane (axis a), NaN where the row says nothing.
struct RowValues {
  std::vector<double> along, value;
};
using RowFn = RowValues (*)(const std::vector<double>& a, const std::vector<double>& b,
                            const std::vector<analysis::CellStats>& cells);
enum class Combine {
  share,  ///< the rows' values are 0 or 1: the share of 1s among the finite ones
  slope,  ///< the least-squares slope of the values over the row coordinate
};

bool cell_stable(const analysis::CellStats& c) { return c.runs > 0 && c.fail_fraction < 0.5; }
bool cell_bounces(const analysis::CellStats& c) {
  return cell_stable(c) && c.bounce_fraction > c.crawl_fraction;
}
bool cell_crawls(const analysis::CellStats& c) {
  return cell_stable(c) && c.crawl_fraction >= c.bounce_fraction;
}

/// The rows' finite (coordinate, value) pairs.
std::pair<std::vector<double>, std::vector<double>> finite_rows(const RowValues& r) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < r.value.size(); ++i)
    if (std::isfinite(r.value[i])) x.push_back(r.along[i]), y.push_back(r.value[i]);
  return {x, y};
}

double combine(const RowValues& r, Combine how) {
  const auto [x, y] = finite_rows(r);
  if (how == Combine::share) return y.empty() ? kNan : analysis::mean(y);
  // the least-squares slope in closed form: exactly 0 for equal values (analysis::fit_line's QR
  // solve gives -4e-18 there, a sign the "> 0" rules would read)
  if (x.size() < 2) return kNan;
  const double mx = analysis::mean(x), my = analysis::mean(y);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0 ? sxy / sxx : kNan;
}

std::string row_list(const RowValues& r) {
  std::string s;
  for (std::size_t i = 0; i < r.value.size(); ++i)
    s += (s.empty() ? "" : ", ") + num(r.along[i], 3) + ": " + num(r.value[i], 3, "-");
  return s;
}

/// A per-row claim: on the ensemble a bootstrap over each cell's runs; on the paper's protocol
/// (one run a cell) Wilson's interval over the rows (share) or the regression t interval over
/// the rows (slope).
Est row_claim(const ClaimBook& B, const std::string& id, const SweepOutcome& o, RowFn rows, Combine how,
              std::string& text) {
  const auto& a = o.axes[0].values;
  const auto& b = o.axes[1].values;
  const RowValues r = rows(a, b, o.cells);
  const double v = combine(r, how);
  text = "per " + o.axes[0].name + " row: " + row_list(r);
  if (Runs{o}.K() > 1)
    return cells_boot(B, id, o, v, [&](const std::vector<analysis::CellStats>& cells) {
      return combine(rows(a, b, cells), how);
    });
  const auto [x, y] = finite_rows(r);
  if (how == Combine::share) {
    int k = 0;
    for (double t : y) k += t > 0.5;
    return analysis::wilson(k, int(y.size()), B.level());
  }
  return analysis::regression_slope(x, y, B.level());
}

/// The crawl-to-bounce jump of each row: 1 where the first stable cell with p >= 0.9 that
/// follows a stable cell with p < 0.5 has a neighbour below it with p < 0.5; NaN where no such
/// pair exists.
RowValues abrupt_rows(const std::vector<double>& a, const std::vector<double>& b,
                      const std::vector<analysis::CellStats>& cells) {
  RowValues r{a, std::vector<double>(a.size(), kNan)};
  for (std::size_t i = 0; i < a.size(); ++i) {
    bool low_seen = false;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const auto& c = cells[i * b.size() + j];
      if (!cell_stable(c) || !std::isfinite(c.p_mean)) continue;
      if (c.p_mean < 0.5) low_seen = true;
      if (c.p_mean >= 0.9 && low_seen) {
        const auto& prev = cells[i * b.size() + j - 1];  // j > 0: a low cell came before
        r.value[i] = cell_stable(prev) && prev.p_mean < 0.5 ? 1 : 0;
        break;
      }
    }
  }
  return r;
}

/// Each row's crawl-to-bounce transition on axis b: the midpoint between the first stable
/// bounce-majority cell that follows a crawl-majority one and the last crawl-majority cell
/// before it; NaN where the row has none.
RowValues transition_rows(const std::vector<double>& a, const std::vector<double>& b,
                          const std::vector<analysis::CellStats>& cells) {
  RowValues r{a, std::vector<double>(a.size(), kNan)};
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::ptrdiff_t last_crawl = -1;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const auto& c = cells[i * b.size() + j];
      if (cell_crawls(c)) last_crawl = std::ptrdiff_t(j);
      if (cell_bounces(c) && last_crawl >= 0) {
        r.value[i] = (b[std::size_t(last_crawl)] + b[j]) / 2;
        break;
      }
    }
  }
  return r;
}

/// Each row's bounce region: the share of its cells that are stable and bounce-majority.
RowValues bounce_extent_rows(const std::vector<double>& a, const std::vector<double>& b,
                             const std::vector<analysis::CellStats>& cells) {
  RowValues r{a, std::vector<double>(a.size(), kNan)};
  for (std::size_t i = 0; i < a.size(); ++i) {
    int k = 0;
    for (std::size_t j = 0; j < b.size(); ++j) k += cell_bounces(cells[i * b.size() + j]);
    r.value[i] = double(k) / double(b.size());
  }
  return r;
}

/// Light bounce, heavy crawl along each row: 1 where the row has bounce- and crawl-majority
/// stable cells and the bounces' mean b is below the crawls'; 0 where it has not; NaN for a
/// row with no stable cell.
RowValues bounce_lighter_rows(const std::vector<double>& a, const std::vector<double>& b,
                              const std::vector<analysis::CellStats>& cells) {
  RowValues r{a, std::vector<double>(a.size(), kNan)};
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::vector<double> bo, cr;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const auto& c = cells[i * b.size() + j];
      if (cell_bounces(c)) bo.push_back(b[j]);
      if (cell_crawls(c)) cr.push_back(b[j]);
    }
    if (bo.empty() && cr.empty()) continue;
    r.value[i] = !bo.empty() && !cr.empty() && analysis::mean(bo) < analysis::mean(cr) ? 1 : 0;
  }
  return r;
}

/// The light rows (a <= 0.75) without a bounce: 1 where no cell of the row is a stable
/// bounce-majority cell; NaN for the heavier rows.
RowValues light_no_bounce_rows(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<analysis::CellStats>& cells) {
  RowValues r{a, std::vector<double>(a.size(), kNan)};
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > 0.75 + 1e-9) continue;
    bool any = false;
    for (std::size_t j = 0; j < b.size(); ++j) any = any || cell_bounces(cells[i * b.size() + j]);
    r.value[i] = any ? 0 : 1;
  }
  return r;
}

void put_row_claim(ClaimBook& B, const std::string& id, const SweepOutcome& o, RowFn rows, Combine how) {
  std::string text;
  const Est e = row_claim(B, id, o, rows, how, text);
  B.put(id, e, (how == Combine::share ? "share of rows " : "slope over rows ") + interval(e) + "; " + text);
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
    if (R.K() == 1 && !cr.empty() && !bo.empty())  // the paper's protocol: one row, one difference
      groups.push_back({analysis::mean(bo) - analysis::mean(cr)});
    else if (cr.size() >= 2 && bo.size() >= 2) {
      groups.push_back(bo);
      groups.push_back(cr);
    }
  }
  if (R.K() == 1 && !groups.empty()) {  // a bootstrap over the rows' differences
    std::vector<double> d;
    for (const auto& g : groups) d.push_back(g[0]);
    const Est e = B.boot(id, {d}, mean_of);
    B.put(id, e,
          "mean F_max of bounces minus crawls, averaged over " + std::to_string(d.size()) +
              " rows: " + interval(e));
    return;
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

/// A plane's claims on random starts (FOLDER), then on the paper's protocol (FOLDER-paper).
void both_protocols(const StudyResults& S, ClaimBook& B, const std::string& folder,
                    void (*claims)(const SweepOutcome&, ClaimBook&)) {
  claims(S.sweep(folder), B);
  B.paper_protocol(true);
  claims(S.sweep(folder + "-paper"), B);
  B.paper_protocol(false);
}

void plane_mg_fmax(const SweepOutcome& pa, ClaimBook& B) {
  const Runs R{pa};
  const double fmin = pa.axes[1].values.front();
  const auto [kf, nf] =
      R.count([&](std::size_t r, const RunMeasures&) { return std::abs(R.b(r) - fmin) < 1e-9; },
              [](const RunMeasures& m) { return !stable(m); });
  B.put("phase_mg_fmax.weak_unstable", analysis::wilson(kf, nf, B.level()),
        std::to_string(kf) + " of " + std::to_string(nf) + " runs fail at F_max = " + num(fmin));
  std::string rows;
  for (double v : pa.limits.value().upper.value) rows += (rows.empty() ? "" : ", ") + num(v, 2);
  const Est su = R.K() > 1
                     ? limits_boot(B, "phase_mg_fmax.strong_unstable", pa,
                                   [](const analysis::Limits& l) { return share_rows(l.upper.value); })
                     : [&] {
                         int k = 0;
                         for (double v : pa.limits.value().upper.value) k += std::isfinite(v);
                         return analysis::wilson(k, int(pa.limits.value().upper.value.size()), B.level());
                       }();
  B.put("phase_mg_fmax.strong_unstable", su, "upper limit per mg row: " + rows);
  crawl_then_bounce(B, "phase_mg_fmax.crawl_then_bounce", pa);
  put_row_claim(B, "phase_mg_fmax.bounce_min_weight", pa, light_no_bounce_rows, Combine::share);
  put_row_claim(B, "phase_mg_fmax.abrupt_jump", pa, abrupt_rows, Combine::share);
}

void measure_plane_mg_fmax(const StudyResults& S, ClaimBook& B) {
  both_protocols(S, B, "phase-mg-fmax", plane_mg_fmax);
}

/// The t interval of the slope of one boundary kind's column estimates, over mg in [lo, hi).
Est boundary_slope(const BoundaryResult& bd, const std::string& folder, double level, const std::string& kind,
                   double lo, double hi, std::string& text) {
  std::vector<double> x, y;
  for (const BoundaryFit& f : bd.fits)
    if (f.kind == kind)
      for (std::size_t i = 0; i < f.curve.along.size(); ++i)
        if (std::isfinite(f.curve.value[i]) && f.curve.along[i] >= lo && f.curve.along[i] < hi)
          x.push_back(f.curve.along[i]), y.push_back(f.curve.value[i]);
  Est e = analysis::regression_slope(x, y, level);
  text = "podia boundary (" + folder + "/boundary.csv): " + kind + " limit at " + std::to_string(x.size()) +
         " mg columns" + (x.empty() ? "" : " in " + num(x.front(), 3) + " .. " + num(x.back(), 3)) +
         ", slope " + interval(e) + " (" + std::to_string(bd.runs) + " runs)";
  e.n = int(bd.runs);
  return e;
}

/// The upper limit's grid slope on the (mg, F_max) plane of each random start alone: the k-th
/// run of every cell, for the first `most` starts.
std::string single_start_slopes(const SweepOutcome& o, std::size_t most) {
  const Runs R{o};
  std::vector<double> slopes;
  for (std::size_t k = 0; k < std::min(most, R.K()); ++k) {
    std::vector<analysis::CellStats> cells(o.cells.size());
    for (std::size_t c = 0; c < o.cells.size(); ++c)
      cells[c] = analysis::cell_stats(std::span<const RunMeasures>(&o.runs[c * R.K() + k], 1));
    slopes.push_back(analysis::stability_limits(o.axes[0].values, o.axes[1].values, cells).upper.slope);
  }
  std::string s;
  for (double v : slopes) s += (s.empty() ? "" : ", ") + num(v, 2);
  std::vector<double> fin;
  for (double v : slopes)
    if (std::isfinite(v)) fin.push_back(v);
  std::sort(fin.begin(), fin.end());
  if (fin.empty()) return "no start alone has an upper-limit slope";
  return "the upper limit's grid slope of each of the first " + std::to_string(slopes.size()) +
         " random starts alone (phase-mg-fmax, the k-th run of every cell): " + s + "; range " +
         num(fin.front(), 2) + " .. " + num(fin.back(), 2);
}

void boundary_claims(const BoundaryResult& bd, const std::string& folder, ClaimBook& B,
                     const std::string& extra) {
  std::string ut;
  const Est us = boundary_slope(bd, folder, B.level(), "upper", -1e300, 1e300, ut);
  B.put("phase_mg_fmax.upper_slope", us, ut + extra);
  if (!B.paper_protocol()) B.put("podia.upper_slope", us, ut);
  for (const bool light : {true, false}) {
    std::string t;
    const Est e =
        boundary_slope(bd, folder, B.level(), "lower", light ? -1e300 : 1.75, light ? 1.75 : 1e300, t);
    B.put(light ? "phase_mg_fmax.lower_rises_light" : "phase_mg_fmax.lower_flat_heavy", e, t);
  }
}

void measure_boundary(const StudyResults& S, ClaimBook& B) {
  boundary_claims(S.boundary, "boundary-mg-fmax", B, "");
  B.paper_protocol(true);
  boundary_claims(S.boundary_paper, "boundary-mg-fmax-paper", B,
                  "; " + single_start_slopes(S.sweep("phase-mg-fmax"), 16));
  B.paper_protocol(false);
}

void plane_gamma_fmax(const SweepOutcome& pb, ClaimBook& B) {
  auto bounded = [](const analysis::Limits& l) {
    int k = 0;
    for (std::size_t i = 0; i < l.lower.value.size(); ++i)
      k += std::isfinite(l.lower.value[i]) && std::isfinite(l.upper.value[i]);
    return l.lower.value.empty() ? kNan : double(k) / double(l.lower.value.size());
  };
  const auto& lm = pb.limits.value();
  int k = 0;
  for (std::size_t i = 0; i < lm.lower.value.size(); ++i)
    k += std::isfinite(lm.lower.value[i]) && std::isfinite(lm.upper.value[i]);
  const Est e = Runs{pb}.K() > 1 ? limits_boot(B, "phase_gamma_fmax.bounded", pb, bounded)
                                 : analysis::wilson(k, int(lm.lower.value.size()), B.level());
  std::string s;
  for (std::size_t i = 0; i < lm.lower.value.size(); ++i)
    s += (s.empty() ? "" : ", ") + num(lm.lower.value[i], 2) + "-" + num(lm.upper.value[i], 2);
  B.put("phase_gamma_fmax.bounded", e, "stable F_max band per gamma row: " + s);
  crawl_then_bounce(B, "phase_gamma_fmax.crawl_then_bounce", pb);
  put_row_claim(B, "phase_gamma_fmax.gamma_brings_crawl_back", pb, transition_rows, Combine::slope);
}

void measure_plane_gamma_fmax(const StudyResults& S, ClaimBook& B) {
  both_protocols(S, B, "phase-gamma-fmax", plane_gamma_fmax);
}

void plane_gamma_mg(const SweepOutcome& pc, ClaimBook& B) {
  put_row_claim(B, "phase_gamma_mg.gamma_shrinks_bounce", pc, bounce_extent_rows, Combine::slope);
  put_row_claim(B, "phase_gamma_mg.light_bounce_heavy_crawl", pc, bounce_lighter_rows, Combine::share);
}

void measure_plane_gamma_mg(const StudyResults& S, ClaimBook& B) {
  both_protocols(S, B, "phase-gamma-mg", plane_gamma_mg);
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
  const Est e = B.boot("cost.correlates_p", {idx}, [&](const Groups& g) {
    std::vector<double> a, b;
    for (double i : g[0]) a.push_back(p[std::size_t(i)]), b.push_back(cost[std::size_t(i)]);
    return analysis::spearman(a, b);
  });
  B.put("cost.correlates_p", e,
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
  if (paper_) {
    out_[id].paper = Estimated{e, std::move(text)};
    return;
  }
  Measured& m = out_[id];
  m.e = e;
  m.text = std::move(text);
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
      {"the walker's bobbing", {"walker2"}, {"walker.bobs"}, measure_walker_bobs},
      {"coordination over time", {"crawl", "bounce"}, {"coordination.emerges"}, measure_emergence},
      {"attachment durations", {"crawl"}, {"attachment.durations_emerge"}, measure_durations},
      {"the bounce's clusters", {"bounce"}, {"bounce.antiphase_clusters"}, measure_antiphase_clusters},
      {"crawl and bounce at the paper's start",
       {"crawl", "bounce"},
       {"crawl.paper_start", "bounce.paper_start", "crawl.forces_weaker", "coordination.not_adjacent"},
       measure_crawl_bounce_runs},
      {"terrain",
       {"crawl", "wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow", "stairs-narrow-h0.25"},
       {"terrain.wavy_fine", "terrain.wavy_long", "terrain.stairs_wide", "terrain.stairs_narrow",
        "terrain.stairs_narrow_text", "podia.terrain_slowdown"},
       measure_terrain},
      {"random starts",
       {"starts", "crawl", "bounce"},
       {"podia.crawl_typical", "podia.bounce_typical", "podia.bounce_share_1", "podia.bounce_share_135",
        "order.crawl_p", "order.bounce_p", "spectrum.bounce_frequency", "spectrum.bounce_amplitude",
        "speed.bounce_faster", "speed.bounce_faster_across", "cost.bounce_costs_more", "stroke.crawl_longer",
        "spectrum.bounce_frequency_across", "spectrum.bounce_amplitude_across",
        "cost.bounce_costs_more_across", "podia.bounce_speed_at_1", "podia.bounce_frequency_at_1",
        "podia.bounce_amplitude_at_1", "podia.bounce_cost_at_1"},
       measure_starts},
      {"the crawl's robustness",
       {"robust-ic", "robust-fmax"},
       {"robust_ic.failure_rises", "robust_fmax.failure_rises", "robust_ic.tight_x", "robust_ic.tight_y",
        "podia.robust_ic_rare", "robust_fmax.wider_x", "robust_fmax.wider_p"},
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
       {"phase-mg-fmax", "phase-mg-fmax-paper"},
       {"phase_mg_fmax.weak_unstable", "phase_mg_fmax.strong_unstable", "phase_mg_fmax.crawl_then_bounce",
        "phase_mg_fmax.bounce_min_weight", "phase_mg_fmax.abrupt_jump"},
       measure_plane_mg_fmax},
      {"the (mg, F_max) limits",
       {"boundary-mg-fmax", "boundary-mg-fmax-paper", "phase-mg-fmax"},
       {"phase_mg_fmax.upper_slope", "podia.upper_slope", "phase_mg_fmax.lower_rises_light",
        "phase_mg_fmax.lower_flat_heavy"},
       measure_boundary},
      {"the (gamma, F_max) plane",
       {"phase-gamma-fmax", "phase-gamma-fmax-paper"},
       {"phase_gamma_fmax.bounded", "phase_gamma_fmax.crawl_then_bounce",
        "phase_gamma_fmax.gamma_brings_crawl_back"},
       measure_plane_gamma_fmax},
      {"the (gamma, mg) plane",
       {"phase-gamma-mg", "phase-gamma-mg-paper"},
       {"phase_gamma_mg.gamma_shrinks_bounce", "phase_gamma_mg.light_bounce_heavy_crawl"},
       measure_plane_gamma_mg},
      {"cost", {"phase-mg-fmax", "phase-gamma-fmax", "phase-gamma-mg"}, {"cost.correlates_p"}, measure_cost},
  };
  return groups;
}

Measurements measure_claims(const StudyResults& R, const ReproduceSizes& Z) {
  Measurements got;
  ClaimBook book(Z, got);
  for (const ClaimGroup& g : claim_groups()) {
    for (std::string_view study : g.reads)
      if (!R.runs.count(std::string(study)) && !R.sweeps.count(std::string(study)) && study != "stand" &&
          study != "boundary-mg-fmax" && study != "boundary-mg-fmax-paper")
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
