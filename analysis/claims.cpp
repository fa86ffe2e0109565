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
    ClaimSpec{
        "walker.bobs", P, "Sec. III (the walker)",
        "\"the body oscillated in the vertical direction and moved forward in the horizontal direction\"",
        "walker2 run: std of y over t > 25", "one deterministic run; 'oscillated' read as a std above 0.01",
        D::above(0.01)},
    ClaimSpec{
        "attachment.durations_emerge", P, "Sec. III (the walker, remark ii)",
        "\"there is no prescribed time period for attachment; the duration of each attachment cycle "
        "emerges from the state-dependent controller\"",
        "crawl run: the durations of the attachments (a foot's attach to its next detach) that start at "
        "t >= 50",
        "coefficient of variation (one deterministic run); 'emerges' read as not one fixed period: CV > 0.05",
        D::above(0.05)},
    // ---- crawl and bounce (Figs. 4-5, movies S2-S3) ---------------------------------------
    ClaimSpec{"crawl.paper_start", P, "Fig. 4 left",
              "the paper's start crawls at F_max = 1 (mg = 1.5, gamma = 50)", "gait of the crawl preset run",
              "1 if crawl, else 0 (one deterministic run)", D::above(0.5)},
    ClaimSpec{"bounce.paper_start", P, "Fig. 4 right", "the same start bounces at F_max = 1.35",
              "gait of the bounce preset run", "1 if bounce, else 0 (one deterministic run)", D::above(0.5)},
    ClaimSpec{"crawl.forces_weaker", P, "Fig. 4e",
              "the active forces of the crawl are weaker than the bounce's",
              "crawl and bounce preset runs: mean |F_a| per foot (a detached foot counts 0), t in [50, 100]",
              "bounce / crawl - 1 (deterministic runs)", D::above(0)},
    ClaimSpec{"coordination.not_adjacent", P, "Fig. 4c-e, Fig. 5b",
              "feet that coordinate are not restricted to adjacent feet (bounce: 2, 3, 6, 7, 9 together)",
              "bounce preset run: share of samples in [50, 100] where a cluster of >= 2 feet "
              "(angles within pi/50) is not a block of consecutive feet",
              "share (one deterministic run)", D::above(0.5)},
    ClaimSpec{
        "coordination.emerges", P, "Sec. III, Fig. 4c-e",
        "\"the tube feet start from the same initial orientation with no clear coordination between them "
        "in the first few steps. But, as time progresses, a coordination pattern emerges\"",
        "bounce run (the paper's start): mean p over [80, 100] minus over [0, 10) (the crawl's p by window "
        "in the text)",
        "difference (one deterministic run); 'emerges' read as p rising by more than 0.2", D::above(0.2)},
    ClaimSpec{
        "bounce.antiphase_clusters", P, "Sec. III, Fig. 4 right",
        "\"a distinguishable bounce frequency at the sea star level and two anti-phase clusters of tube "
        "feet\"",
        "bounce run, t in [50, 100]: feet split by the sign of the correlation of their sin(theta) with "
        "foot 1's; the correlation of the two groups' mean sin(theta)",
        "correlation (one deterministic run); anti-phase read as below -0.5", D::below(-0.5)},
    ClaimSpec{"spectrum.bounce_frequency", P, "Fig. 5a",
              "the bounce's vertical oscillation has a conspicuous frequency, the crawl's does not",
              "random starts at F_max = 1.35: spectral peak share of y, bounces minus crawls (same F_max)",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"spectrum.bounce_amplitude", P, "Fig. 5a", "the bounce's vertical oscillation is larger",
              "random starts at F_max = 1.35: std of y, bounces minus crawls",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"spectrum.bounce_frequency_across", P, "Fig. 5a (its two runs)",
              "the bounce at F_max = 1.35 has a dominant frequency of vertical oscillation that the crawl at "
              "F_max = 1 lacks",
              "random starts: spectral peak share of y, bounces at F_max = 1.35 minus crawls at 1",
              "difference of means, bootstrap (Cohen's d in the text)", D::above(0)},
    ClaimSpec{"spectrum.bounce_amplitude_across", P, "Fig. 5a (its two runs)",
              "the bounce at F_max = 1.35 oscillates vertically more than the crawl at F_max = 1",
              "random starts: std of y, bounces at F_max = 1.35 minus crawls at 1",
              "difference of means, bootstrap (Cohen's d in the text)", D::above(0)},
    ClaimSpec{"order.crawl_p", P, "Fig. 5b, Sec. IV",
              "in the crawl p hovers around 0.3 (between 0.2 and 0.5)",
              "random starts at F_max = 1: mean p over [80, 100] of the crawling runs", "mean, bootstrap",
              D::inside(0.2, 0.5)},
    ClaimSpec{"order.bounce_p", P, "Fig. 5b, Sec. IV", "in the bounce p converges to 1",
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
    // ---- robustness of the crawl (Figs. 6-7) ---------------------------------------------
    ClaimSpec{"robust_ic.failure_rises", P, "Fig. 6a",
              "the failure rate tends to rise with the noise in the initial angles",
              "robust-ic: failure share at noise >= 0.4 theta_max minus at noise <= 0.1",
              "Newcombe interval (Cochran-Armitage p reported); 'rises' read as by more than 5 points",
              D::above(0.05)},
    ClaimSpec{"robust_ic.tight_x", P, "Fig. 6c", "the x-displacement stays tight under initial-angle noise",
              "robust-ic, stable runs at noise > 0: coefficient of variation of the x-displacement",
              "bootstrap; 'tight' read as CV < 0.1", D::below(0.1)},
    ClaimSpec{"robust_ic.tight_y", P, "Fig. 6d", "the mean height stays tight under initial-angle noise",
              "robust-ic, stable runs at noise > 0: coefficient of variation of the mean height",
              "bootstrap; 'tight' read as CV < 0.1", D::below(0.1)},
    ClaimSpec{"robust_fmax.failure_rises", P, "Fig. 7a",
              "the failure rate generally rises with the F_max heterogeneity",
              "robust-fmax: failure share at noise >= 0.4 minus at noise <= 0.1",
              "Newcombe interval (Cochran-Armitage p reported); 'rises' read as by more than 5 points",
              D::above(0.05)},
    ClaimSpec{"robust_fmax.wider_x", P, "Fig. 7c vs 6c",
              "F_max heterogeneity spreads the x-displacement more than initial-angle noise",
              "stable runs at noise > 0: std of x-displacement, robust-fmax over robust-ic",
              "ratio of stds, bootstrap", D::above(1)},
    ClaimSpec{"robust_fmax.wider_p", P, "Fig. 7b vs 6b",
              "F_max heterogeneity varies the coordination (p) more than initial-angle noise",
              "stable runs at noise > 0: std of p, robust-fmax over robust-ic", "ratio of stds, bootstrap",
              D::above(1)},
    // ---- terrain (Figs. 8-9, movies S4-S5) ----------------------------------------
    ClaimSpec{"terrain.wavy_fine", P, "Fig. 8a, S4", "it crawls on y = 0.2 sin(2 pi x) without retuning",
              "wavy-fine run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.wavy_long", P, "Fig. 8b, S4", "it crawls on y = 0.3 sin(2 pi x / 5) without retuning",
              "wavy-long run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.stairs_wide", P, "Fig. 9a, S5", "it climbs stairs w = 5, h = 0.5 without retuning",
              "stairs-wide run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.stairs_narrow", P, "Fig. 9b, S5",
              "it climbs stairs w = 1, h = 0.2 (caption; text 0.25) without retuning",
              "stairs-narrow run: 1 if stable and moving forward", "one deterministic run", D::above(0.5)},
    ClaimSpec{"terrain.stairs_narrow_text", P, "Sec. III text, Fig. 9b",
              "it climbs stairs w = 1, h = 0.25 (the text's height; the caption's is 0.2) without retuning",
              "stairs-narrow run at stair_height = 0.25: 1 if stable and moving forward",
              "one deterministic run", D::above(0.5)},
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
    // ---- phase planes (Fig. 10) -----------------------------------------------------------
    ClaimSpec{"phase_mg_fmax.weak_unstable", P, "Fig. 10a",
              "\"For weak tube feet (tube feet where F_max is small), the motion is unstable and the sea "
              "star can neither crawl nor bounce.\"",
              "(mg, F_max) at gamma = 50: failure share at the lowest F_max row", "Wilson interval",
              D::above(0.5)},
    ClaimSpec{"phase_mg_fmax.strong_unstable", P, "Fig. 10a",
              "\"As F_max increases further, the motion becomes unstable again.\"",
              "(mg, F_max): share of mg rows with a finite upper F_max limit",
              "bootstrap over the runs of each cell", D::above(0.5)},
    ClaimSpec{"phase_mg_fmax.crawl_then_bounce", P, "Fig. 10a",
              "\"As F_max increases for a given mg, the sea star first crawls, then transitions to a "
              "bouncing mode.\"",
              "(mg, F_max), stable runs below each row's upper limit: mean F_max of bounces minus of crawls",
              "difference of means, bootstrap (paper's start: a bootstrap over the rows' differences)",
              D::above(0)},
    ClaimSpec{
        "phase_mg_fmax.bounce_min_weight", P, "Fig. 10a",
        "\"As F_max increases for a given mg, the sea star first crawls, then transitions to a bouncing "
        "mode, provided that the weight exceeds a minimum value.\"",
        "(mg, F_max), each light mg row (mg <= 0.75): 1 if none of its cells is stable with a bounce "
        "majority",
        "share of the light rows: ensemble, bootstrap over each cell's runs; paper's start, Wilson over "
        "rows",
        D::above(0.5)},
    ClaimSpec{
        "phase_mg_fmax.abrupt_jump", P, "Fig. 10a",
        "\"The transition from crawling to bouncing happens abruptly with the coordination order "
        "parameter increasing sharply to 1.\"",
        "(mg, F_max), each mg row with a stable cell of p >= 0.9 after one of p < 0.5: 1 if the first "
        "such cell's neighbour below it (one F_max step) is stable with p < 0.5",
        "share of those rows: ensemble, bootstrap over each cell's runs; paper's start, Wilson over rows",
        D::above(0.5)},
    ClaimSpec{
        "phase_mg_fmax.upper_slope", P, "Fig. 10a",
        "\"Meanwhile the upper limit seems to increase linearly with mg, with an approximate slope of 0.7.\"",
        "(mg, F_max) at gamma = 50, podia boundary (boundary-mg-fmax): least-squares slope of the "
        "upper limit's column estimates over mg",
        "regression t interval over the columns; 'about 0.7' read as 0.55-0.85", D::inside(0.55, 0.85)},
    ClaimSpec{"phase_mg_fmax.lower_rises_light", P, "Fig. 10a",
              "\"The lower limit seems to increase linearly with mg for light sea stars\"",
              "(mg, F_max), podia boundary: slope of the lower limit's column estimates over mg < 1.75",
              "regression t interval over the columns", D::above(0)},
    ClaimSpec{"phase_mg_fmax.lower_flat_heavy", P, "Fig. 10a",
              "\"... and becomes independent of the weight as the sea star weight exceeds mg = 1.75.\"",
              "(mg, F_max), podia boundary: slope of the lower limit's column estimates over mg >= 1.75",
              "regression t interval over the columns; flat read as |slope| <= 0.1", D::inside(-0.1, 0.1)},
    ClaimSpec{"phase_gamma_fmax.bounded", P, "Fig. 10b",
              "\"Once again, we observe that in order to achieve stable locomotion, F_max should be bounded "
              "above and below.\"",
              "(gamma, F_max): share of gamma rows with both a lower and an upper limit",
              "bootstrap over the runs of each cell", D::above(0.5)},
    ClaimSpec{
        "phase_gamma_fmax.crawl_then_bounce", P, "Fig. 10b",
        "\"The sea star behavior as a function of F_max and gamma, for mg = 2, exhibits similar trend in the "
        "transition from crawling to bouncing as F_max increases.\"",
        "(gamma, F_max), stable runs below each row's upper limit: mean F_max of bounces minus of crawls",
        "difference of means, bootstrap (paper's start: a bootstrap over the rows' differences)",
        D::above(0)},
    ClaimSpec{"phase_gamma_fmax.gamma_brings_crawl_back", P, "Fig. 10b",
              "\"As gamma increases, inertial effects decrease, inducing a transition back to crawling for a "
              "given value of F_max.\"",
              "(gamma, F_max), each gamma row: the crawl-to-bounce transition F_max (midway between the last "
              "crawl-majority and the first bounce-majority stable cell)",
              "least-squares slope of the transition over gamma: ensemble, bootstrap over each cell's runs; "
              "paper's start, regression t interval over rows",
              D::above(0)},
    ClaimSpec{"phase_gamma_mg.gamma_shrinks_bounce", P, "Fig. 10c",
              "\"Increasing gamma decreases the inertial effects and decreases the region of the parameter "
              "space where bouncing occurs.\"",
              "(gamma, mg) at F_max = 1.5, each gamma row: the share of its mg cells that are stable with a "
              "bounce majority",
              "least-squares slope of that share over gamma: ensemble, bootstrap over each cell's runs; "
              "paper's start, regression t interval over rows",
              D::below(0)},
    ClaimSpec{
        "phase_gamma_mg.light_bounce_heavy_crawl", P, "Fig. 10c",
        "\"For a given gamma, at lower load mg, the sea star bounces but as mg increases, it transitions "
        "to crawling.\"",
        "(gamma, mg), each gamma row: 1 if it has bounce- and crawl-majority stable cells and the "
        "bounces' mean mg is below the crawls'",
        "share of rows: ensemble, bootstrap over each cell's runs; paper's start, Wilson over rows",
        D::above(0.5)},
    // ---- cost (Fig. 11, Sec. IV) ---------------------------------------------------------
    ClaimSpec{"cost.correlates_p", P, "Fig. 11, Sec. IV",
              "the cost of locomotion is (strongly) correlated with the order parameter",
              "stable runs of the three planes: Spearman rank correlation of cost of locomotion and p",
              "bootstrap; 'strong' read as > 0.5", D::above(0.5)},
    ClaimSpec{"cost.bounce_costs_more", P, "Fig. 11, Sec. IV",
              "the bounce costs more than the crawl (speed traded for efficiency)",
              "random starts at F_max = 1.35: cost of locomotion, bounces minus crawls (same F_max)",
              "difference of means, bootstrap", D::above(0)},
    ClaimSpec{"cost.bounce_costs_more_across", P, "Fig. 11, Sec. IV (the paper's two runs)",
              "the bounce at F_max = 1.35 costs more than the crawl at F_max = 1",
              "random starts: cost of locomotion, bounces at F_max = 1.35 minus crawls at 1",
              "difference of means, bootstrap (Cohen's d in the text)", D::above(0)},
    ClaimSpec{"cost.work_budget", P, "Sec. IV",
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
    ClaimSpec{"podia.bounce_share_1", O, "docs/model.md §5",
              "about 1 random start in 9 bounces at F_max = 1 (43 of 400, 10.7%)",
              "random starts at F_max = 1: share that bounce", "Wilson interval", D::inside(0.07, 0.15)},
    ClaimSpec{"podia.bounce_share_135", O, "docs/model.md §5",
              "about 2 random starts in 5 bounce at F_max = 1.35 (171 of 400, 42.7%)",
              "random starts at F_max = 1.35: share that bounce", "Wilson interval", D::inside(0.35, 0.5)},
    ClaimSpec{"podia.bounce_speed_at_1", O, "docs/model.md §5",
              "at F_max = 1 the bounces are slower than the crawls (2.05 against 2.21)",
              "random starts at F_max = 1: mean speed, bounces minus crawls",
              "difference of means, bootstrap (Cohen's d in the text)", D::below(0)},
    ClaimSpec{"podia.bounce_frequency_at_1", O, "docs/model.md §5",
              "at F_max = 1 too, the bounces have the larger spectral peak share",
              "random starts at F_max = 1: spectral peak share of y, bounces minus crawls",
              "difference of means, bootstrap (Cohen's d in the text)", D::above(0)},
    ClaimSpec{"podia.bounce_amplitude_at_1", O, "docs/model.md §5",
              "at F_max = 1 too, the bounces oscillate vertically more",
              "random starts at F_max = 1: std of y, bounces minus crawls",
              "difference of means, bootstrap (Cohen's d in the text)", D::above(0)},
    ClaimSpec{"podia.bounce_cost_at_1", O, "docs/model.md §5",
              "at F_max = 1 the bounces cost more than the crawls",
              "random starts at F_max = 1: cost of locomotion, bounces minus crawls",
              "difference of means, bootstrap (Cohen's d in the text)", D::above(0)},
    ClaimSpec{"podia.upper_slope", O, "docs/model.md §5",
              "the upper F_max limit's slope in mg is about 0.5-0.6", "as phase_mg_fmax.upper_slope",
              "regression t interval over the columns", D::inside(0.45, 0.65)},
    ClaimSpec{"podia.crawl_typical", O, "generalises Fig. 4 left",
              "a star at F_max = 1 crawls (the paper shows one random start; is it typical?)",
              "random starts at F_max = 1: share that crawl (failed runs count as not crawling)",
              "Wilson interval", D::above(0.5)},
    ClaimSpec{"podia.bounce_typical", O, "generalises Fig. 4 right",
              "a star at F_max = 1.35 bounces (one start shown; is it typical?)",
              "random starts at F_max = 1.35: share that bounce (failed runs count as not bouncing)",
              "Wilson interval", D::above(0.5)},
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
