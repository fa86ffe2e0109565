#include "analysis/claims.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace podia::analysis {
namespace {

using D = Decision;
constexpr Source P = Source::paper, O = Source::podia;

// The table. Paraphrases are podia's words; `where` says where the paper says it. Thresholds
// that the paper does not give (what "tight", "strong" or "about" mean) are podia's reading,
// stated in the decision; docs/reproduce.md explains each.
constexpr std::array kClaims = {
    // ---- the standing foot (Sec. II A, the vertical equation) ------------------------------
    ClaimSpec{"stand.extension_slower", P, "Sec. II A (standing foot)",
              "under weight, a foot takes longer to extend from l_min to l_max than to contract back",
              "standing foot (podia stand): extension time T_ext and contraction time T_con of each cycle",
              "T_ext / T_con - 1, mean over the cycles after the first (deterministic)", D::above(0)},
    ClaimSpec{"stand.unstable_sideways", P, "Sec. II A",
              "a single foot's vertical oscillation is unstable to any non-vertical perturbation", "-", "-",
              D::above(0),
              "podia's standing foot is one-dimensional (l = y); a tilted single foot is not modelled"},
    // ---- the two-foot walker (Fig. 3, movie S1) -------------------------------------------
    ClaimSpec{"walker.antiphase", P, "Fig. 3, Sec. III",
              "two feet with no imposed pattern fall into anti-phase; the body bobs and moves forward",
              "walker2 run (the paper's start): share of consecutive detachments, t > 25, made by "
              "alternate feet, when the run is stable and x(50) > 0 (else 0)",
              "share (one deterministic run)", D::above(0.9)},
    // ---- crawl and bounce (Figs. 4-5, movies S2-S3) ---------------------------------------
    ClaimSpec{"fig4.crawl_start", P, "Fig. 4 left",
              "the paper's start crawls at F_max = 1 (mg = 1.5, gamma = 50)", "gait of the crawl preset run",
              "1 if crawl, else 0 (one deterministic run)", D::above(0.5)},
    ClaimSpec{"fig4.bounce_start", P, "Fig. 4 right", "the same start bounces at F_max = 1.35",
              "gait of the bounce preset run", "1 if bounce, else 0 (one deterministic run)", D::above(0.5)},
    ClaimSpec{"fig4.crawl_typical", P, "Fig. 4 left (generalised)",
              "a star at F_max = 1 crawls (the paper shows one random start; is it typical?)",
              "random starts at F_max = 1: share that crawl (failed runs count as not crawling)",
              "Wilson interval", D::above(0.5)},
    ClaimSpec{"fig4.bounce_typical", P, "Fig. 4 right (generalised)",
              "a star at F_max = 1.35 bounces (one start shown; is it typical?)",
              "random starts at F_max = 1.35: share that bounce (failed runs count as not bouncing)",
              "Wilson interval", D::above(0.5)},
    ClaimSpec{"fig4.crawl_forces_weaker", P, "Fig. 4e",
              "the active forces of the crawl are weaker than the bounce's",
              "crawl and bounce preset runs: mean |F_a| per foot (a detached foot counts 0), t in [50, 100]",
              "bounce / crawl - 1 (deterministic runs)", D::above(0)},
    ClaimSpec{"fig4.clusters_not_adjacent", P, "Fig. 4c-e, Fig. 5b",
              "feet that coordinate are not restricted to adjacent feet (bounce: 2, 3, 6, 7, 9 together)",
              "bounce preset run: share of samples in [50, 100] where a cluster of >= 2 feet "
              "(angles within pi/50) is not a block of consecutive feet",
              "share (one deterministic run)", D::above(0.5)},
    ClaimSpec{"fig5a.bounce_frequency", P, "Fig. 5a",
              "the bounce's vertical oscillation has a conspicuous frequency, the crawl's does not",
              "random starts at F_max = 1.35: spectral peak share of y, bounces minus crawls (same F_max)",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"fig5a.bounce_amplitude", P, "Fig. 5a", "the bounce's vertical oscillation is larger",
              "random starts at F_max = 1.35: std of y, bounces minus crawls",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"fig5b.crawl_p", P, "Fig. 5b, Sec. IV",
              "in the crawl p hovers around 0.3 (between 0.2 and 0.5)",
              "random starts at F_max = 1: mean p over [80, 100] of the crawling runs", "mean, bootstrap",
              D::inside(0.2, 0.5)},
    ClaimSpec{"fig5b.bounce_p", P, "Fig. 5b, Sec. IV", "in the bounce p converges to 1",
              "random starts at F_max = 1.35: mean p of the bouncing runs", "mean, bootstrap",
              D::above(0.95)},
    ClaimSpec{"stroke.crawl_longer", P, "Sec. III (crawl vs bounce)",
              "the power stroke is about 35% longer in the crawl than in the bounce",
              "random starts: mean stroke of crawls at F_max = 1 over bounces at F_max = 1.35, minus 1",
              "ratio of means, bootstrap; 'about 35%' read as 25-45%", D::inside(0.25, 0.45)},
    ClaimSpec{"speed.bounce_faster", P, "Abstract, Sec. I, Sec. III (cost)",
              "the bounce is faster than the crawl (speed at a higher cost)",
              "random starts at F_max = 1.35: mean speed, bounces minus crawls (same F_max)",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"speed.bounce_faster_across", P, "Sec. I, Fig. 4",
              "the star bounces to go faster: the F_max = 1.35 bounce outruns the F_max = 1 crawl",
              "random starts: mean speed of bounces at 1.35 minus crawls at 1.0",
              "difference of means, bootstrap", D::above(0)},
    // ---- robustness of the crawl (Figs. 7-8) ---------------------------------------------
    ClaimSpec{"fig7.failure_rises", P, "Fig. 7a",
              "the failure rate tends to rise with the noise in the initial angles",
              "robust-ic: failure share at noise >= 0.4 theta_max minus at noise <= 0.1",
              "Newcombe interval (Cochran-Armitage p reported); 'rises' read as by more than 5 points",
              D::above(0.05)},
    ClaimSpec{"fig7.tight_x", P, "Fig. 7c", "the x-displacement stays tight under initial-angle noise",
              "robust-ic, stable runs at noise > 0: coefficient of variation of the x-displacement",
              "bootstrap; 'tight' read as CV < 0.1", D::below(0.1)},
    ClaimSpec{"fig7.tight_y", P, "Fig. 7d", "the mean height stays tight under initial-angle noise",
              "robust-ic, stable runs at noise > 0: coefficient of variation of the mean height",
              "bootstrap; 'tight' read as CV < 0.1", D::below(0.1)},
    ClaimSpec{"fig8.failure_rises", P, "Fig. 8a",
              "the failure rate generally rises with the F_max heterogeneity",
              "robust-fmax: failure share at noise >= 0.4 minus at noise <= 0.1",
              "Newcombe interval (Cochran-Armitage p reported); 'rises' read as by more than 5 points",
              D::above(0.05)},
    ClaimSpec{"fig8.wider_x", P, "Fig. 8c vs 7c",
              "F_max heterogeneity spreads the x-displacement more than initial-angle noise",
              "stable runs at noise > 0: std of x-displacement, robust-fmax over robust-ic",
              "ratio of stds, bootstrap", D::above(1)},
    ClaimSpec{"fig8.wider_p", P, "Fig. 8b vs 7b",
              "F_max heterogeneity varies the coordination (p) more than initial-angle noise",
              "stable runs at noise > 0: std of p, robust-fmax over robust-ic", "ratio of stds, bootstrap",
              D::above(1)},
    // ---- terrain (Figs. 6 and stairs, movies S4-S5) ----------------------------------------
    ClaimSpec{"terrain.wavy_fine", P, "Fig. 6a, S4", "it crawls on y = 0.2 sin(2 pi x) without retuning",
              "wavy-fine run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.wavy_long", P, "Fig. 6b, S4", "it crawls on y = 0.3 sin(2 pi x / 5) without retuning",
              "wavy-long run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.stairs_wide", P, "stairs figure a, S5",
              "it climbs stairs w = 5, h = 0.5 without retuning",
              "stairs-wide run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.stairs_narrow", P, "stairs figure b, S5",
              "it climbs stairs w = 1, h = 0.2 (caption; text 0.25) without retuning",
              "stairs-narrow run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    // ---- robustness of the bounce (movies S6-S9) -------------------------------------------
    ClaimSpec{"bounce.robust_weak_ic", P, "Sec. III, S6-S9",
              "the bounce survives weak noise (std <= 10-15%) in the initial angles",
              "the bounce start (F_max = 1.35), initial angles perturbed at 0.1 theta_max: share that bounce",
              "Wilson interval", D::above(0.5)},
    ClaimSpec{"bounce.lost_strong_ic", P, "Sec. III, S6-S9",
              "stronger initial-angle noise loses the bounce: stable runs crawl instead",
              "the bounce start, noise >= 0.3 theta_max: share of stable runs that bounce", "Wilson interval",
              D::below(0.5)},
    ClaimSpec{"bounce.robust_weak_fmax", P, "Sec. III, S6-S9",
              "the bounce survives weak F_max heterogeneity (std <= 10-15%)",
              "the bounce start, per-foot F_max ~ Normal(1.35, 0.1 x 1.35): share that bounce",
              "Wilson interval", D::above(0.5)},
    ClaimSpec{"bounce.lost_strong_fmax", P, "Sec. III, S6-S9",
              "stronger F_max heterogeneity loses the bounce: stable runs crawl instead",
              "the bounce start, F_max noise >= 0.3: share of stable runs that bounce", "Wilson interval",
              D::below(0.5)},
    ClaimSpec{"bounce.robust_weak_substrate", P, "Sec. III, S6-S9",
              "the bounce survives weak perturbations of the substrate",
              "the bounce start on y = a sin(2 pi x) and y = a sin(2 pi x / 5), a = 0.01 ... 0.05 (10 runs): "
              "share that bounce",
              "share (deterministic runs)", D::above(0.5)},
    ClaimSpec{"bounce.lost_strong_substrate", P, "Sec. III, S6-S9",
              "on a rougher substrate the bounce is lost: stable runs crawl instead",
              "the bounce start on both wavy substrates, a = 0.2, 0.25, 0.3 (6 runs): share of stable runs "
              "that bounce",
              "share (deterministic runs)", D::below(0.5)},
    // ---- phase planes (Fig. 9) -----------------------------------------------------------
    ClaimSpec{"fig9a.weak_unstable", P, "Fig. 9a", "weak feet (small F_max) can neither crawl nor bounce",
              "(mg, F_max) at gamma = 50: failure share at the lowest F_max row", "Wilson interval",
              D::above(0.5)},
    ClaimSpec{"fig9a.strong_unstable", P, "Fig. 9a", "raising F_max further makes the motion unstable again",
              "(mg, F_max): share of mg rows with a finite upper F_max limit",
              "bootstrap over the runs of each cell", D::above(0.5)},
    ClaimSpec{"fig9a.crawl_then_bounce", P, "Fig. 9a",
              "as F_max rises at a given mg the star first crawls, then bounces",
              "(mg, F_max), stable runs below each row's upper limit: mean F_max of bounces minus of crawls",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"fig9a.bounce_min_weight", P, "Fig. 9a",
              "bouncing appears only once the weight exceeds a minimum (inertia is needed)",
              "(mg, F_max), stable runs: bounce share at mg >= 1.5 minus at the lightest mg (<= 0.75)",
              "Newcombe interval", D::above(0)},
    ClaimSpec{"fig9a.abrupt_jump", P, "Fig. 9a",
              "the crawl-to-bounce transition is abrupt: p jumps sharply to 1",
              "(mg, F_max), stable runs: share with transitional p in [0.5, 0.9)", "Wilson interval",
              D::below(0.1)},
    ClaimSpec{"fig9a.upper_slope", P, "Fig. 9a",
              "the upper F_max limit rises with mg at a slope of about 0.7",
              "(mg, F_max) at gamma = 50, podia boundary (boundary-mg-fmax): least-squares slope of the "
              "upper limit's column estimates over mg",
              "regression t interval over the columns; 'about 0.7' read as 0.55-0.85", D::inside(0.55, 0.85)},
    ClaimSpec{"fig9a.lower_rises_light", P, "Fig. 9a",
              "the lower F_max limit rises linearly with mg for light stars",
              "(mg, F_max), podia boundary: slope of the lower limit's column estimates over mg < 1.75",
              "regression t interval over the columns", D::above(0)},
    ClaimSpec{"fig9a.lower_flat_heavy", P, "Fig. 9a",
              "beyond mg ~ 1.75 the lower F_max limit no longer depends on the weight",
              "(mg, F_max), podia boundary: slope of the lower limit's column estimates over mg >= 1.75",
              "regression t interval over the columns; flat read as |slope| <= 0.1", D::inside(-0.1, 0.1)},
    ClaimSpec{"fig9b.bounded", P, "Fig. 9b", "at mg = 2, F_max is bounded above and below for stable motion",
              "(gamma, F_max): share of gamma rows with both a lower and an upper limit",
              "bootstrap over the runs of each cell", D::above(0.5)},
    ClaimSpec{
        "fig9b.crawl_then_bounce", P, "Fig. 9b", "as F_max rises, crawl comes first, then bounce",
        "(gamma, F_max), stable runs below each row's upper limit: mean F_max of bounces minus of crawls",
        "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"fig9b.gamma_brings_crawl_back", P, "Fig. 9b",
              "raising gamma (less inertia) brings the crawl back at a given F_max",
              "(gamma, F_max), stable runs: bounce share at gamma <= 40 minus at gamma >= 70",
              "Newcombe interval", D::above(0)},
    ClaimSpec{"fig9c.gamma_shrinks_bounce", P, "Fig. 9c",
              "at F_max = 1.5, raising gamma shrinks the region where the star bounces",
              "(gamma, mg), stable runs: bounce share at gamma <= 40 minus at gamma >= 70",
              "Newcombe interval", D::above(0)},
    ClaimSpec{
        "fig9c.light_bounce_heavy_crawl", P, "Fig. 9c",
        "at a given gamma, light stars bounce and heavier ones crawl",
        "(gamma, mg), stable runs only (failed runs excluded, counted apart): bounce share at mg <= 1.5 "
        "minus at mg >= 2",
        "Newcombe interval", D::above(0)},
    // ---- cost (Fig. 10, Sec. IV) ---------------------------------------------------------
    ClaimSpec{"fig10.cost_correlates_p", P, "Fig. 10, Sec. IV",
              "the cost of locomotion is (strongly) correlated with the order parameter",
              "stable runs of the three planes: Spearman rank correlation of cost of locomotion and p",
              "bootstrap; 'strong' read as > 0.5", D::above(0.5)},
    ClaimSpec{"fig10.bounce_costs_more", P, "Fig. 10, Sec. IV",
              "the bounce costs more than the crawl (speed traded for efficiency)",
              "random starts at F_max = 1.35: cost of locomotion, bounces minus crawls (same F_max)",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"sec4.work_budget", P, "Sec. IV",
              "the transitions come with more active work relative to the work dissipated or spent lifting",
              "-", "-", D::above(0), "podia does not split the work budget into damping and lifting terms"},

    // ---- podia's own expectations: its earlier measurements (docs/model.md §5), NOT the paper's --
    ClaimSpec{"podia.walker_speed", O, "docs/model.md §5",
              "the walker moves about 0.68 length units a time unit", "walker2 run: x(50) / 50",
              "one deterministic run", D::inside(0.66, 0.70)},
    ClaimSpec{"podia.walker_stride", O, "docs/model.md §5", "the walker's stride period is about 3.3",
              "walker2 run: mean interval between foot 1's detachments, t > 25", "one deterministic run",
              D::inside(3.2, 3.4)},
    ClaimSpec{"podia.terrain_slowdown", O, "docs/model.md §5",
              "on terrain the crawl is 10-20% slower than on flat ground",
              "the four terrain runs: 1 - speed / flat crawl speed, the largest of the four",
              "four deterministic runs", D::inside(0.10, 0.20)},
    ClaimSpec{"podia.bounce_share_1", O, "docs/model.md §5", "about 1 random start in 4 bounces at F_max = 1",
              "random starts at F_max = 1: share that bounce", "Wilson interval", D::inside(0.15, 0.35)},
    ClaimSpec{"podia.bounce_share_135", O, "docs/model.md §5",
              "about 1 random start in 2 bounces at F_max = 1.35",
              "random starts at F_max = 1.35: share that bounce", "Wilson interval", D::inside(0.4, 0.6)},
    ClaimSpec{"podia.upper_slope", O, "docs/model.md §5",
              "the upper F_max limit's slope in mg is about 0.5-0.6", "as fig9a.upper_slope",
              "regression t interval over the columns", D::inside(0.45, 0.65)},
    ClaimSpec{"podia.robust_ic_rare", O, "docs/model.md §5",
              "under initial-angle noise failures are rare (0-10%)",
              "robust-ic: failure share over all levels", "Wilson interval", D::below(0.1)},
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

std::string_view to_string(Verdict v) {
  switch (v) {
    case Verdict::agrees:
      return "agrees";
    case Verdict::differs:
      return "differs";
    case Verdict::inconclusive:
      return "inconclusive";
    case Verdict::not_run:
      return "not run";
  }
  return "?";
}

Verdict decide(const Estimate& e, const Decision& d) {
  if (std::isnan(e.value) || std::isnan(e.lo) || std::isnan(e.hi)) return Verdict::inconclusive;
  switch (d.kind) {
    case Decision::Kind::above:
      if (e.lo > d.a) return Verdict::agrees;
      if (e.hi < d.a) return Verdict::differs;
      return Verdict::inconclusive;
    case Decision::Kind::below:
      if (e.hi < d.a) return Verdict::agrees;
      if (e.lo > d.a) return Verdict::differs;
      return Verdict::inconclusive;
    case Decision::Kind::inside:
      if (d.a <= e.lo && e.hi <= d.b) return Verdict::agrees;
      if (e.hi < d.a || e.lo > d.b) return Verdict::differs;
      return Verdict::inconclusive;
  }
  return Verdict::inconclusive;
}

std::string describe(const Decision& d) {
  switch (d.kind) {
    case Decision::Kind::above:
      return "> " + fmt(d.a);
    case Decision::Kind::below:
      return "< " + fmt(d.a);
    case Decision::Kind::inside:
      return "in [" + fmt(d.a) + ", " + fmt(d.b) + "]";
  }
  return "?";
}

std::span<const ClaimSpec> claims() { return kClaims; }

const ClaimSpec* find_claim(std::string_view id) {
  for (const auto& c : kClaims)
    if (c.id == id) return &c;
  return nullptr;
}

}  // namespace podia::analysis
