// Cell statistics and stability limits on hand-built runs and grids.
#include "analysis/cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace podia::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

RunMeasures make(Gait g, double p, double speed, double cost, double cot) {
  RunMeasures m;
  m.gait = g;
  m.failure = g == Gait::unstable ? Failure::stall : Failure::none;
  m.mean_p = p;
  m.mean_speed = speed;
  m.cost_of_locomotion = cost;
  m.cost_of_transport = cot;
  return m;
}

TEST(CellStats, FractionsAndMomentsOverStableRuns) {
  const std::vector<RunMeasures> runs{
      make(Gait::unstable, 0.1, 0.01, 50, 60),  // left out of every mean
      make(Gait::crawl, 0.3, 0.4, 1, 2),
      make(Gait::crawl, 0.4, 0.6, 3, 4),
      make(Gait::bounce, 1.0, 0.5, 2, 6),
  };
  const CellStats c = cell_stats(runs);
  EXPECT_EQ(c.runs, 4);
  EXPECT_DOUBLE_EQ(c.fail_fraction, 0.25);
  EXPECT_DOUBLE_EQ(c.crawl_fraction, 0.5);
  EXPECT_DOUBLE_EQ(c.bounce_fraction, 0.25);
  EXPECT_NEAR(c.p_mean, 1.7 / 3, 1e-12);
  // sample std of {0.3, 0.4, 1.0}: deviations -4/15, -1/6, 13/30
  const double m = 1.7 / 3;
  const double ss = (0.3 - m) * (0.3 - m) + (0.4 - m) * (0.4 - m) + (1.0 - m) * (1.0 - m);
  EXPECT_NEAR(c.p_std, std::sqrt(ss / 2), 1e-12);
  EXPECT_NEAR(c.speed_mean, 0.5, 1e-12);
  EXPECT_NEAR(c.speed_std, 0.1, 1e-12);  // sqrt((0.01 + 0.01 + 0) / 2)
  EXPECT_NEAR(c.cost_mean, 2.0, 1e-12);
  EXPECT_NEAR(c.cot_mean, 4.0, 1e-12);
}

TEST(CellStats, NoStableRunGivesNaNMeans) {
  const std::vector<RunMeasures> runs{make(Gait::unstable, 0.2, 0.0, 1, 1),
                                      make(Gait::unstable, 0.3, 0.0, 1, 1)};
  const CellStats c = cell_stats(runs);
  EXPECT_DOUBLE_EQ(c.fail_fraction, 1.0);
  EXPECT_TRUE(std::isnan(c.p_mean));
  EXPECT_TRUE(std::isnan(c.speed_mean));
  EXPECT_TRUE(std::isnan(c.cot_mean));
  const CellStats one = cell_stats(std::vector<RunMeasures>{make(Gait::crawl, 0.3, 0.4, 1, 2)});
  EXPECT_DOUBLE_EQ(one.p_mean, 0.3);
  EXPECT_TRUE(std::isnan(one.p_std));  // a std needs two runs
  const CellStats none = cell_stats(std::span<const RunMeasures>{});
  EXPECT_EQ(none.runs, 0);
  EXPECT_TRUE(std::isnan(none.fail_fraction));
}

CellStats cell(bool stable, bool bounce) {
  CellStats c{};
  c.runs = 10;
  c.fail_fraction = stable ? 0.1 : 0.9;
  c.bounce_fraction = stable && bounce ? 0.7 : 0.0;
  c.crawl_fraction = 1 - c.fail_fraction - c.bounce_fraction;
  return c;
}

// Grid: a = 1..4, b = 0.0, 0.1, ..., 4.0. Stable for 5 <= ib <= 10 + 5 ia; bounce from
// ib = 8 + 5 ia. So lower = 0.45, upper = 0.1 (10.5 + 5 ia) = 0.55 + 0.5 a,
// boundary = 0.1 (7.5 + 5 ia) = 0.25 + 0.5 a.
struct Grid {
  std::vector<double> a{1, 2, 3, 4}, b;
  std::vector<CellStats> cells;
  Grid() {
    for (int ib = 0; ib <= 40; ++ib) b.push_back(0.1 * ib);
    for (int ia = 0; ia < 4; ++ia)
      for (int ib = 0; ib <= 40; ++ib) cells.push_back(cell(ib >= 5 && ib <= 10 + 5 * ia, ib >= 8 + 5 * ia));
  }
  CellStats& at(int ia, int ib) { return cells[static_cast<std::size_t>(ia * 41 + ib)]; }
};

TEST(StabilityLimits, LinearUpperLimitIsRecovered) {
  Grid g;
  const Limits L = stability_limits(g.a, g.b, g.cells);
  for (int ia = 0; ia < 4; ++ia) {
    EXPECT_NEAR(L.lower.value[ia], 0.45, 1e-12);
    EXPECT_NEAR(L.upper.value[ia], 0.55 + 0.5 * g.a[ia], 1e-12);
    EXPECT_NEAR(L.boundary.value[ia], 0.25 + 0.5 * g.a[ia], 1e-12);
  }
  EXPECT_EQ(L.upper.along, g.a);
  EXPECT_EQ(L.upper.points, 4);
  EXPECT_NEAR(L.upper.slope, 0.5, 1e-12);
  EXPECT_NEAR(L.upper.intercept, 0.55, 1e-12);
  EXPECT_NEAR(L.upper.r2, 1.0, 1e-12);
  EXPECT_NEAR(L.lower.slope, 0.0, 1e-12);
  EXPECT_NEAR(L.lower.intercept, 0.45, 1e-12);
  EXPECT_NEAR(L.boundary.slope, 0.5, 1e-12);
  EXPECT_NEAR(L.boundary.intercept, 0.25, 1e-12);
}

TEST(StabilityLimits, OnlyTheLowestBandCountsAndOpenEndsAreNaN) {
  Grid g;
  for (int ib = 35; ib <= 38; ++ib) g.at(0, ib) = cell(true, true);     // a second, higher band
  for (int ib = 0; ib <= 40; ++ib) g.at(3, ib) = cell(ib >= 5, false);  // stable to the end
  for (int ib = 0; ib < 5; ++ib) g.at(1, ib) = cell(true, false);       // stable from the start
  const Limits L = stability_limits(g.a, g.b, g.cells);
  EXPECT_NEAR(L.upper.value[0], 1.05, 1e-12);    // the first band's top, not the second's
  EXPECT_TRUE(std::isnan(L.upper.value[3]));     // band touches the end: no limit seen
  EXPECT_TRUE(std::isnan(L.boundary.value[3]));  // no bounce in that band
  EXPECT_TRUE(std::isnan(L.lower.value[1]));     // band touches the start
  EXPECT_EQ(L.upper.points, 3);
  EXPECT_NEAR(L.upper.slope, 0.5, 1e-12);  // still exact on the three finite points
  EXPECT_EQ(L.lower.points, 3);
  EXPECT_EQ(L.boundary.points, 3);
}

TEST(StabilityLimits, FineGridsBridgeSingleCellFlipsAndSkipNoise) {
  // 41 cells along b: gap = 41 / 20 = 2. Holes of 1 and 2 unstable cells inside the band are
  // bridged; a lone stable cell below the band (noise) does not start it; a hole of 3 ends it.
  Grid g;
  g.at(0, 7) = cell(false, false);                                     // 1-cell hole
  g.at(1, 9) = cell(false, false), g.at(1, 10) = cell(false, false);   // 2-cell hole
  g.at(2, 1) = cell(true, false);                                      // lone stable cell
  for (int ib = 12; ib <= 14; ++ib) g.at(3, ib) = cell(false, false);  // 3-cell hole: the band ends
  const Limits L = stability_limits(g.a, g.b, g.cells);
  EXPECT_NEAR(L.upper.value[0], 1.05, 1e-12);
  EXPECT_NEAR(L.upper.value[1], 1.55, 1e-12);
  EXPECT_NEAR(L.lower.value[2], 0.45, 1e-12);
  EXPECT_NEAR(L.upper.value[2], 2.05, 1e-12);
  EXPECT_NEAR(L.upper.value[3], 1.15, 1e-12);  // (b_11 + b_12) / 2
  // a coarse grid (< 20 cells) keeps strictly contiguous bands
  std::vector<double> b{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<CellStats> row;
  for (int ib = 0; ib < 10; ++ib) row.push_back(cell(ib >= 2 && ib != 5 && ib <= 7, false));
  const std::vector<double> a{1};
  const Limits C = stability_limits(a, b, row);
  EXPECT_NEAR(C.lower.value[0], 1.5, 1e-12);
  EXPECT_NEAR(C.upper.value[0], 4.5, 1e-12);
}

TEST(StabilityLimits, BandThatStartsBouncingPutsBoundaryOnLowerLimit) {
  Grid g;
  for (int ib = 5; ib <= 10; ++ib) g.at(0, ib) = cell(true, true);
  const Limits L = stability_limits(g.a, g.b, g.cells);
  EXPECT_NEAR(L.boundary.value[0], L.lower.value[0], 1e-12);
}

TEST(StabilityLimits, RowWithoutStableCellsAndThresholds) {
  Grid g;
  for (int ib = 0; ib <= 40; ++ib) g.at(2, ib) = cell(false, false);
  const Limits L = stability_limits(g.a, g.b, g.cells);
  EXPECT_TRUE(std::isnan(L.lower.value[2]));
  EXPECT_TRUE(std::isnan(L.upper.value[2]));
  EXPECT_EQ(L.upper.points, 3);
  // A fail threshold of 0.95 makes every cell stable: no limits at all, fits NaN.
  const Limits all = stability_limits(g.a, g.b, g.cells, 0.95);
  EXPECT_EQ(all.upper.points, 0);
  EXPECT_TRUE(std::isnan(all.upper.slope));
  EXPECT_TRUE(std::isnan(all.lower.r2));
}

TEST(StabilityLimits, BadShapesThrow) {
  Grid g;
  std::vector<CellStats> short_cells(g.cells.begin(), g.cells.end() - 1);
  EXPECT_THROW(stability_limits(g.a, g.b, short_cells), std::invalid_argument);
  std::vector<double> b = g.b;
  std::swap(b[3], b[4]);
  EXPECT_THROW(stability_limits(g.a, b, g.cells), std::invalid_argument);
}

TEST(FitLine, LeastSquaresByHand) {
  // (0,0), (1,1), (2,0): slope 0, intercept 1/3, SS_res = SS_tot -> r2 = 0.
  LimitCurve c{{0, 1, 2, 3}, {0, 1, 0, nan}, 0, 0, 0, 0};
  fit_line(c);
  EXPECT_EQ(c.points, 3);
  EXPECT_NEAR(c.slope, 0.0, 1e-12);
  EXPECT_NEAR(c.intercept, 1.0 / 3, 1e-12);
  EXPECT_NEAR(c.r2, 0.0, 1e-12);
  LimitCurve one{{0, 1}, {2, nan}, 0, 0, 0, 0};
  fit_line(one);
  EXPECT_EQ(one.points, 1);
  EXPECT_TRUE(std::isnan(one.slope));
}

}  // namespace
}  // namespace podia::analysis
