// analysis/stats.hpp and analysis/claims.hpp: hand-worked intervals, the verdict rule, and the
// claims table itself (ids unique, the Fig. 9c claim as the paper states it, podia's own
// expectations kept apart from the paper's).
#include "analysis/claims.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "analysis/stats.hpp"

namespace {

using namespace podia::analysis;

TEST(Stats, QuantilesMatchTheTables) {
  EXPECT_NEAR(normal_quantile(0.95), 1.959964, 1e-6);
  EXPECT_NEAR(normal_quantile(0.99), 2.575829, 1e-6);
  EXPECT_NEAR(t_quantile(0.95, 1), 12.706, 2e-3);
  EXPECT_NEAR(t_quantile(0.95, 2), 4.303, 1e-3);
  EXPECT_NEAR(t_quantile(0.95, 5), 2.5706, 1e-4);
  EXPECT_NEAR(t_quantile(0.95, 3), 3.1824, 1e-4);
  EXPECT_NEAR(t_quantile(0.95, 10), 2.228, 1e-3);
  EXPECT_NEAR(t_quantile(0.95, 30), 2.042, 1e-3);
}

TEST(Stats, WilsonByHand) {
  // k = 0, n = 20, z = 1.96: [0, z^2 / (n + z^2)] = [0, 0.1611]
  const Estimate e = wilson(0, 20, 0.95);
  EXPECT_EQ(e.value, 0);
  EXPECT_EQ(e.lo, 0);
  EXPECT_NEAR(e.hi, 0.16113, 1e-4);
  // k = 5, n = 10: symmetric about 0.5, [0.2366, 0.7634]
  const Estimate h = wilson(5, 10, 0.95);
  EXPECT_NEAR(h.lo, 0.23659, 1e-4);
  EXPECT_NEAR(h.hi, 0.76341, 1e-4);
  EXPECT_EQ(h.n, 10);
  const Estimate none = wilson(0, 0, 0.95);
  EXPECT_TRUE(std::isnan(none.value));
}

TEST(Stats, NewcombeByHand) {
  // 0 of 20 minus 0 of 20: d = 0, interval [-0.1611, 0.1611]
  const Estimate d = newcombe(0, 20, 0, 20, 0.95);
  EXPECT_EQ(d.value, 0);
  EXPECT_NEAR(d.lo, -0.16113, 1e-4);
  EXPECT_NEAR(d.hi, 0.16113, 1e-4);
  // Newcombe (1998) example 1: 56/70 - 48/80 = 0.2, [0.0524, 0.3339]
  const Estimate n = newcombe(56, 70, 48, 80, 0.95);
  EXPECT_NEAR(n.value, 0.2, 1e-12);
  EXPECT_NEAR(n.lo, 0.0524, 1e-3);
  EXPECT_NEAR(n.hi, 0.3339, 1e-3);
}

TEST(Stats, RegressionSlopeAndTrend) {
  const std::vector<double> x = {0, 1, 2, 3, 4}, y = {1, 3, 5, 7, 9};  // exact line: zero width
  const Estimate s = regression_slope(x, y, 0.95);
  EXPECT_NEAR(s.value, 2, 1e-12);
  EXPECT_NEAR(s.lo, 2, 1e-9);
  EXPECT_NEAR(s.hi, 2, 1e-9);
  const std::vector<double> yn = {0, 2, 1, 4, 3};  // b = 0.8, se = sqrt(3.6 / 3 / 10)
  const Estimate t = regression_slope(x, yn, 0.95);
  EXPECT_NEAR(t.value, 0.8, 1e-12);
  EXPECT_NEAR(t.hi - t.value, 3.1824 * std::sqrt(0.12), 1e-3);
  // a rise in failures gives a small one-sided p; a flat record none
  const std::vector<double> w = {0, 1, 2};
  const std::vector<int> rising = {0, 5, 10}, flat = {3, 3, 3}, n = {20, 20, 20};
  EXPECT_LT(trend_p_value(w, rising, n), 0.001);
  EXPECT_NEAR(trend_p_value(w, flat, n), 0.5, 1e-12);
}

TEST(Stats, SpearmanAndBootstrapAreDeterministic) {
  const std::vector<double> x = {1, 2, 3, 4, 5}, y = {2, 4, 8, 16, 32};
  EXPECT_NEAR(spearman(x, y), 1.0, 1e-12);
  const std::vector<double> yr = {5, 4, 3, 2, 1};
  EXPECT_NEAR(spearman(x, yr), -1.0, 1e-12);
  std::vector<std::vector<double>> g = {{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
  auto m = [](const std::vector<std::vector<double>>& v) { return mean(v[0]); };
  const Estimate a = bootstrap(g, m, 0.95, 500, 7), b = bootstrap(g, m, 0.95, 500, 7);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_EQ(a.value, 5.5);
  EXPECT_LT(a.lo, 5.5);
  EXPECT_GT(a.hi, 5.5);
  // about mean +- 1.96 sd / sqrt(n) = 5.5 +- 1.78
  EXPECT_NEAR(a.hi - a.lo, 2 * 1.78, 0.6);
}

TEST(Verdict, RulesByHand) {
  EXPECT_EQ(decide({0.3, 0.1, 0.5, 20}, Decision::above(0)), Verdict::agrees);
  EXPECT_EQ(decide({-0.3, -0.5, -0.1, 20}, Decision::above(0)), Verdict::differs);
  EXPECT_EQ(decide({0.1, -0.1, 0.3, 20}, Decision::above(0)), Verdict::inconclusive);
  // "rises by more than 5 points": no failures in 200 runs a side differs, in 40 it cannot say
  EXPECT_EQ(decide(newcombe(0, 200, 0, 200, 0.95), Decision::above(0.05)), Verdict::differs);
  EXPECT_EQ(decide(newcombe(0, 40, 0, 40, 0.95), Decision::above(0.05)), Verdict::inconclusive);
  EXPECT_EQ(decide({0.05, 0.01, 0.09, 20}, Decision::below(0.1)), Verdict::agrees);
  EXPECT_EQ(decide({0.35, 0.3, 0.4, 20}, Decision::inside(0.25, 0.45)), Verdict::agrees);
  EXPECT_EQ(decide({0.1, 0.05, 0.2, 20}, Decision::inside(0.25, 0.45)), Verdict::differs);
  EXPECT_EQ(decide({0.3, 0.2, 0.4, 20}, Decision::inside(0.25, 0.45)), Verdict::inconclusive);
  EXPECT_EQ(decide({NAN, 0, 1, 0}, Decision::above(0.5)), Verdict::inconclusive);
  // a deterministic measurement: a zero-width interval
  EXPECT_EQ(decide({1, 1, 1, 1, true}, Decision::above(0.5)), Verdict::agrees);
}

// The --quick guarantee: a quick estimate (fewer runs) whose interval is wide is inconclusive,
// never the opposite of the full run's verdict. Here the same true bounce shares are measured
// with few and with many runs; every wider interval that contains the narrower one keeps its
// verdict or becomes inconclusive.
TEST(Verdict, AWiderIntervalNeverFlipsTheVerdict) {
  const std::vector<Decision> rules = {Decision::above(0.5), Decision::below(0.1), Decision::above(0.05),
                                       Decision::inside(0.25, 0.45)};
  for (const Decision& d : rules)
    for (double lo = -1; lo <= 1; lo += 0.05)
      for (double w = 0; w <= 1; w += 0.05) {
        const Estimate narrow{lo + w / 2, lo, lo + w, 400};
        const Verdict full = decide(narrow, d);
        for (double grow = 0; grow <= 0.6; grow += 0.05)
          for (double skew = 0; skew <= 1; skew += 0.25) {
            const Estimate wide{narrow.value, lo - grow * skew, lo + w + grow * (1 - skew), 40};
            const Verdict quick = decide(wide, d);
            EXPECT_TRUE(quick == full || quick == Verdict::inconclusive)
                << describe(d) << " narrow [" << narrow.lo << ", " << narrow.hi << "] wide [" << wide.lo
                << ", " << wide.hi << "]";
          }
      }
  // concretely: 7 of 8 quick runs bounce at 95%: [0.53, 0.98] agrees with "> 0.5"; 5 of 8
  // is [0.31, 0.86]: inconclusive, where 300 of 600 runs would say inconclusive too and
  // 150 of 600 differs; a quick 5/8 never says "differs"
  EXPECT_EQ(decide(wilson(5, 8, 0.95), Decision::above(0.5)), Verdict::inconclusive);
  EXPECT_EQ(decide(wilson(150, 600, 0.95), Decision::above(0.5)), Verdict::differs);
  EXPECT_EQ(decide(wilson(2, 8, 0.95), Decision::above(0.5)), Verdict::inconclusive);
}

TEST(ClaimsTable, IdsAreUniqueAndEveryClaimSaysWhereAndHow) {
  std::set<std::string> ids;
  bool podia_started = false;
  for (const ClaimSpec& c : claims()) {
    EXPECT_TRUE(ids.insert(std::string(c.id)).second) << c.id;
    EXPECT_FALSE(c.where.empty()) << c.id;
    EXPECT_FALSE(c.says.empty()) << c.id;
    if (c.why_not.empty()) {
      EXPECT_NE(c.measure, "-") << c.id;
      EXPECT_NE(c.statistic, "-") << c.id;
    }
    // the paper's claims come first, then podia's own; podia's ids say so
    if (c.source == Source::podia) podia_started = true;
    EXPECT_EQ(c.source == Source::podia, podia_started) << c.id;
    EXPECT_EQ(c.source == Source::podia, std::string(c.id).rfind("podia.", 0) == 0) << c.id;
  }
  EXPECT_GE(ids.size(), 40u);
  EXPECT_EQ(find_claim("nope"), nullptr);
}

TEST(ClaimsTable, PodiasOwnNumbersAreNotThePapers) {
  // the walker's 0.68 and 3.3 and the terrain's 10-20% are podia's measurements (docs/model.md §5):
  // no claim of the paper may quote them
  for (const ClaimSpec& c : claims()) {
    if (c.source != Source::paper) continue;
    for (const char* own : {"0.68", "3.3", "10-20%", "model.md"})
      EXPECT_EQ(std::string(c.says).find(own), std::string::npos) << c.id << " quotes " << own;
  }
  for (const char* id : {"podia.walker_speed", "podia.walker_stride", "podia.terrain_slowdown"}) {
    const ClaimSpec* c = find_claim(id);
    ASSERT_NE(c, nullptr) << id;
    EXPECT_EQ(c->source, Source::podia);
  }
}

TEST(ClaimsTable, Fig10cIsStatedAsThePaperStatesIt) {
  // Fig. 10c: "for a given gamma, at lower load mg, the sea star bounces but as mg increases, it
  // transitions to crawling": quoted, and read row by row (one gamma row at a time)
  const ClaimSpec* c = find_claim("phase_gamma_mg.light_bounce_heavy_crawl");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->source, Source::paper);
  EXPECT_EQ(std::string(c->where), "Fig. 10c");
  const std::string says(c->says), measure(c->measure);
  EXPECT_NE(says.find("\"For a given gamma, at lower load mg, the sea star bounces"), std::string::npos)
      << says;
  EXPECT_EQ(says.find("needs enough weight"), std::string::npos) << says;
  EXPECT_NE(measure.find("each gamma row"), std::string::npos) << measure;
  EXPECT_EQ(c->decision.kind, Decision::Kind::above);
  EXPECT_EQ(c->decision.a, 0.5);
  EXPECT_EQ(decide({0.8, 0.6, 0.95, 19}, c->decision), Verdict::agrees);   // most rows bounce light
  EXPECT_EQ(decide({0.2, 0.05, 0.4, 19}, c->decision), Verdict::differs);  // most rows do not
  // no claim of the paper says bouncing needs enough weight in Fig. 10c
  for (const ClaimSpec& k : claims())
    if (std::string(k.where).find("10c") != std::string::npos) {
      EXPECT_EQ(std::string(k.says).find("enough weight"), std::string::npos) << k.id;
    }
}

// Ids name no figure (the figure is in `where`, as the supplied paper numbers them), and no
// claim of the paper is podia's generalisation of it.
TEST(ClaimsTable, IdsCarryNoFigureNumberAndWhereNumbersThePapersFigures) {
  for (const ClaimSpec& k : claims()) {
    const std::string id(k.id);
    EXPECT_FALSE(id.size() > 3 && id.rfind("fig", 0) == 0 && std::isdigit(static_cast<unsigned char>(id[3])))
        << id;
    if (k.source == Source::paper) EXPECT_EQ(std::string(k.where).find("generalis"), std::string::npos) << id;
  }
  EXPECT_EQ(std::string(find_claim("robust_ic.tight_x")->where), "Fig. 6c");
  EXPECT_EQ(std::string(find_claim("robust_fmax.failure_rises")->where), "Fig. 7a");
  EXPECT_EQ(std::string(find_claim("terrain.wavy_fine")->where), "Fig. 8a, S4");
  EXPECT_EQ(std::string(find_claim("terrain.stairs_wide")->where), "Fig. 9a, S5");
  EXPECT_EQ(std::string(find_claim("phase_mg_fmax.upper_slope")->where), "Fig. 10a");
  EXPECT_EQ(std::string(find_claim("cost.correlates_p")->where), "Fig. 11, Sec. IV");
  EXPECT_EQ(find_claim("podia.crawl_typical")->source, Source::podia);
  EXPECT_EQ(find_claim("podia.bounce_typical")->source, Source::podia);
}

TEST(ClaimsTable, ClaimsPodiaCannotTestSayWhy) {
  int not_run = 0;
  for (const ClaimSpec& c : claims())
    if (!c.why_not.empty()) {
      ++not_run;
      EXPECT_GT(c.why_not.size(), 20u) << c.id;
    }
  EXPECT_GE(not_run, 1);
}

}  // namespace
