// study/boundary.hpp: the probe scheduler. Bisection on synthetic statistics whose
// crossings can be worked out by hand, the seeding of a column from its neighbours, the
// errors of bad boundary documents, and real probes equal to the grid sweep's cells bit for bit.
#include "study/boundary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "config/boundary_config.hpp"
#include "config/run_config.hpp"
#include "config/sweep_config.hpp"

namespace podia {
namespace {

/// As the command reads a document: the axes in their written order (outer first, inner last).
BoundarySpec spec_of(const std::string& text) {
  return parse_boundary(finish_sweep_table(parse_toml(text, "test"), {}));
}

/// A synthetic ensemble: start k of the probe at inner value x fails (a stall) when x >= thr(k, outer),
/// and a stable start bounces when x >= bthr(outer).
RoundRunner synthetic(
    const BoundarySpec& spec, std::function<double(int, double)> thr,
    std::vector<std::int64_t>* seen = nullptr,
    std::function<double(double)> bthr = [](double) { return 1e9; }) {
  return [&spec, thr, seen, bthr](const std::vector<std::int64_t>& runs) {
    std::vector<analysis::RunMeasures> out;
    for (std::int64_t r : runs) {
      if (seen) seen->push_back(r);
      const int K = spec.grid.states, n = spec.inner_points();
      const int k = int(r % K), i = int((r / K) % n), c = int(r / K / n);
      const double outer = spec.has_outer() ? spec.grid.axes.front().values[std::size_t(c)] : 0.0;
      analysis::RunMeasures m;
      const bool fails = spec.inner_value(i) >= thr(k, outer);
      m.failure = fails ? analysis::Failure::stall : analysis::Failure::none;
      m.gait = fails                                ? analysis::Gait::unstable
               : spec.inner_value(i) >= bthr(outer) ? analysis::Gait::bounce
                                                    : analysis::Gait::crawl;
      m.mean_p = spec.inner_value(i);  // a measure that is the inner value itself
      out.push_back(m);
    }
    return out;
  };
}

const char* kOneAxis =
    "[model]\npreset = \"crawl\"\n[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n"
    "initial_states = 4\n[boundary]\nresolution = 0.1\n";

/// A one-axis search, F_max 0..1 scanned in `steps` values, to 0.1, K = 4 (`extra` appended to
/// its [boundary] table), of starts that fail from thr[k]; its first crossing is an upper limit.
BoundaryResult upper_search(int steps, const std::string& extra, const std::vector<double>& thr) {
  const BoundarySpec s = spec_of(
      "[model]\npreset = \"crawl\"\n[sweep]\nfmax = {from = 0.0, to = 1.0, steps = " + std::to_string(steps) +
      "}\ninitial_states = 4\n[boundary]\nresolution = 0.1\n" + extra);
  BoundaryResult R = find_boundaries(s, synthetic(s, [thr](int k, double) { return thr[std::size_t(k)]; }));
  EXPECT_GE(R.crossings.size(), 1u);
  if (!R.crossings.empty()) {
    EXPECT_EQ(R.crossings[0].kind, "upper");
  }
  return R;
}

TEST(Boundary, GridIsTheSweepsAtTheResolutionAndTheScanIsSnappedToIt) {
  const BoundarySpec s = spec_of(kOneAxis);
  ASSERT_EQ(s.inner_points(), 11);
  EXPECT_EQ(s.scan, (std::vector<int>{0, 5, 10}));
  // the values a sweep with steps = 11 has, bit for bit
  for (int i = 0; i < 11; ++i) EXPECT_EQ(s.inner_value(i), 0.0 + (1.0 - 0.0) * double(i) / 10.0);
  EXPECT_EQ(s.grid_run(0, 3, 2), 3 * 4 + 2);
}

TEST(Boundary, BisectsAStepToTheResolution) {
  // every start fails from x = 0.43: f = 0 up to 0.4, 1 from 0.5. Scan 0, 0.5, 1 -> bracket
  // (0, 0.5); midpoints 0.2 (f 0), 0.3 (0), 0.4 (0) -> (0.4, 0.5); the level 0.5 interpolates to 0.45.
  const BoundarySpec s = spec_of(kOneAxis);
  std::vector<std::int64_t> seen;
  const BoundaryResult R = find_boundaries(s, synthetic(
                                                  s, [](int, double) { return 0.43; }, &seen));
  ASSERT_EQ(R.crossings.size(), 2u);
  const Crossing& up = R.crossings[0];
  EXPECT_EQ(up.kind, "upper");
  EXPECT_DOUBLE_EQ(up.bracket_lo, 0.4);
  EXPECT_DOUBLE_EQ(up.bracket_hi, 0.5);
  EXPECT_DOUBLE_EQ(up.estimate, 0.45);
  EXPECT_EQ(up.probes, 5);  // the scan's two ends and three midpoints
  EXPECT_LE(up.lo, up.bracket_lo);
  EXPECT_GE(up.hi, up.bracket_hi);
  // every stable run crawls: the bounce fraction never crosses, and says so
  EXPECT_EQ(R.crossings[1].kind, "no_transition");
  EXPECT_FALSE(R.crossings[1].resolved());
  EXPECT_EQ(R.rounds, 4);            // scan + 3 bisection rounds
  EXPECT_EQ(R.runs, 6 * 4);          // 6 probes of 4 starts
  EXPECT_EQ(seen.size(), 24u);       // each probe integrated once
  EXPECT_EQ(R.probes.count(4), 1u);  // probe (0, 0.4)
  EXPECT_EQ(R.probes.count(1), 0u);  // 0.1 never probed
}

TEST(Boundary, BisectsAGradedFractionAndInterpolatesTheLevel) {
  // start k fails from x = 0.43 + 0.1 k: f(0.5) = 1/4, f(0.6) = 2/4, f(0.7) = 3/4, f(1) = 1.
  // Scan: f(0) = 0, f(0.5) = 0.25, f(1) = 1 -> bracket (0.5, 1); midpoints 0.7 (0.75 -> hi),
  // 0.6 (0.5 >= level -> hi) -> (0.5, 0.6); interpolation of 0.5 between 0.25 and 0.5: 0.6.
  const BoundarySpec s = spec_of(kOneAxis);
  const BoundaryResult R = find_boundaries(s, synthetic(s, [](int k, double) { return 0.43 + 0.1 * k; }));
  ASSERT_GE(R.crossings.size(), 1u);
  EXPECT_EQ(R.crossings[0].kind, "upper");
  EXPECT_DOUBLE_EQ(R.crossings[0].bracket_lo, 0.5);
  EXPECT_DOUBLE_EQ(R.crossings[0].bracket_hi, 0.6);
  EXPECT_NEAR(R.crossings[0].estimate, 0.6, 1e-12);
  // the interval: 1.96 sqrt(0.25 / 4) / slope, the slope of the line through the probes at
  // 0.5, 0.6, 0.7, 1.0 (f = .25, .5, .75, 1): least squares gives 1.5 -> half-width 0.327,
  // clipped to the scan bracket [0.5, 1]
  EXPECT_DOUBLE_EQ(R.crossings[0].lo, 0.5);
  EXPECT_NEAR(R.crossings[0].hi, 0.6 + 1.96 * 0.25 / 1.5, 0.02);
}

TEST(Boundary, TheIntervalReachesOverProbesThatDoNotDifferFromTheLevel) {
  // Starts fail from 0.15, 0.43, 0.65, 0.95 (K = 4, so a fraction differs from 0.5 only at 0 or
  // 1: |f - 0.5| > 1.96 sqrt(0.25 / 4) = 0.49). Scan 0, 0.3, 0.5, 0.8, 1 (0.25 and 0.75 snapped):
  // f = 0, 1/4, 2/4, 3/4, 1 -> bracket (0.3, 0.5); midpoint 0.4 (1/4) -> (0.4, 0.5), estimate 0.5.
  // The slope through 0.3, 0.4, 0.5 is 1.25, so the half-width is 1.96 * 0.25 / 1.25 = 0.392.
  // Below, the scan bracket's end 0.3 holds (0 at x = 0 differs). Above, the probe at 0.8
  // (f = 3/4) does not differ from the level: the interval reaches it, past the scan bracket,
  // and stops there because f(1) = 1 does.
  ASSERT_EQ(spec_of("[model]\npreset = \"crawl\"\n[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 5}\n"
                    "[boundary]\nresolution = 0.1\n")
                .scan,
            (std::vector<int>{0, 3, 5, 8, 10}));
  const BoundaryResult R = upper_search(5, "", {0.15, 0.43, 0.65, 0.95});
  ASSERT_GE(R.crossings.size(), 1u);
  const Crossing& up = R.crossings[0];
  EXPECT_DOUBLE_EQ(up.bracket_lo, 0.4);
  EXPECT_DOUBLE_EQ(up.bracket_hi, 0.5);
  EXPECT_NEAR(up.estimate, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(up.lo, 0.3);  // the scan bracket's end: 0.5 - 0.392 lies below it
  EXPECT_DOUBLE_EQ(up.hi, 0.8);  // was 0.5, the scan bracket's end, before the reach
}

TEST(Boundary, ProbesInAWideIntervalTakeMoreStartsUpToMaxStarts) {
  // Start k fails from 0.205 + 0.04 ((7 k) mod 16): 16 starts spread evenly over 0.205..0.805.
  // With K = 4 (0.205, 0.485, 0.765, 0.405): scan 0, 0.5, 1 -> f = 0, 3/4, 1; midpoints 0.2 (0),
  // 0.3 (1/4), 0.4 (1/4) -> bracket (0.4, 0.5), estimate 0.45, interval [0.2, 0.5] (0 at 0.2
  // differs from the level, 1 at 1.0 bounds the scan bracket): wider than 2 steps. So the
  // probes at 0.2 .. 0.5 take 8 starts (f(0.4) = 3/8, f(0.5) = 5/8: still [0.2, 0.5]), then 16:
  // f(0.3) = 3/16, f(0.4) = 5/16, f(0.5) = 8/16. The estimate is then 0.4 + (0.5 - 5/16) /
  // (3/16) 0.1 = 0.5, the 16-start grid's; 3/16 at 0.3 differs, so the interval is [0.3, 0.5].
  const std::string doc =
      "[model]\npreset = \"crawl\"\n[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n"
      "initial_states = 4\n[boundary]\nresolution = 0.1\n";
  auto thr = [](int k, double) { return 0.205 + 0.04 * double((7 * k) % 16); };
  const BoundarySpec plain = spec_of(doc);
  const BoundaryResult P = find_boundaries(plain, synthetic(plain, thr));
  ASSERT_GE(P.crossings.size(), 1u);
  EXPECT_NEAR(P.crossings[0].estimate, 0.45, 1e-12);
  EXPECT_DOUBLE_EQ(P.crossings[0].lo, 0.2);
  EXPECT_DOUBLE_EQ(P.crossings[0].hi, 0.5);

  const BoundarySpec s = spec_of(doc + "max_starts = 16\n");
  EXPECT_EQ(s.starts, 4);
  EXPECT_EQ(s.grid.states, 16);      // runs are numbered for 16 starts a probe
  EXPECT_EQ(s.grid_runs(), 11 * 4);  // the grid it is measured against: 4 starts a cell
  std::vector<std::int64_t> seen;
  const BoundaryResult R = find_boundaries(s, synthetic(s, thr, &seen));
  ASSERT_GE(R.crossings.size(), 1u);
  const Crossing& up = R.crossings[0];
  EXPECT_EQ(up.kind, "upper");
  EXPECT_DOUBLE_EQ(up.bracket_lo, 0.4);
  EXPECT_DOUBLE_EQ(up.bracket_hi, 0.5);
  EXPECT_NEAR(up.estimate, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(up.lo, 0.3);
  EXPECT_DOUBLE_EQ(up.hi, 0.5);
  EXPECT_EQ(up.extra_runs, 4 * 12);
  for (int i : {2, 3, 4, 5}) EXPECT_EQ(R.probes.at(i).size(), 16u) << "probe " << i;
  for (int i : {0, 10}) EXPECT_EQ(R.probes.at(i).size(), 4u) << "probe " << i;
  EXPECT_EQ(R.runs, 6 * 4 + 4 * 12);
  EXPECT_EQ(R.rounds, 4 + 2);  // the search's, then two doublings
  // every run once; a probe's first 4 are the 4-start search's (start k, the same draw)
  EXPECT_EQ(std::set<std::int64_t>(seen.begin(), seen.end()).size(), seen.size());
  for (std::size_t r = 0; r < 24; ++r) EXPECT_LT(seen[r] % 16, 4) << "run " << seen[r];
  // off by default, and refused below initial_states
  EXPECT_EQ(spec_of(doc).grid.states, 4);
  EXPECT_THROW(spec_of(doc + "max_starts = 2\n"), ConfigError);
}

TEST(Boundary, ABracketThatMoreStartsOverturnIsFoundAgainAndBisected) {
  // Starts fail from 0.15, 0.45, 0.95, 0.35 (K = 4), then 0.65, 0.75, 0.85, 0.95 (max_starts 8).
  // With 4: scan 0, 0.5, 1 -> f = 0, 3/4, 1; midpoints 0.2 (1/4), 0.3 (1/4), 0.4 (2/4) ->
  // bracket (0.3, 0.4), estimate 0.4, interval [0.0547, 0.5]. The probes at 0.2 .. 0.5 take 8:
  // f = 1/8, 1/8, 2/8, 3/8: the bracket's ends agree. The column's pair that differs nearest the
  // estimate is (0.5, 1.0); bisected with 8-start probes: 0.7 (4/8 -> hi), 0.6 (3/8 -> lo) ->
  // (0.6, 0.7), estimate 0.7, where the 8-start fraction crosses. Its interval reaches 1.0, whose
  // probe then takes 8 starts too (f = 1). Rounds: 4 + 4; runs: 6 x 4 + 4 x 4 + 8 + 8 + 4.
  const BoundaryResult R =
      upper_search(3, "max_starts = 8\n", {0.15, 0.45, 0.95, 0.35, 0.65, 0.75, 0.85, 0.95});
  ASSERT_GE(R.crossings.size(), 1u);
  const Crossing& up = R.crossings[0];
  EXPECT_DOUBLE_EQ(up.bracket_lo, 0.6);
  EXPECT_DOUBLE_EQ(up.bracket_hi, 0.7);
  EXPECT_NEAR(up.estimate, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(up.hi, 1.0);
  // lo: 0.7 - 1.96 sqrt(0.25 / 8) / 1.0855 (the slope through the probes at 0.2 .. 0.7 and 1.0)
  EXPECT_NEAR(up.lo, 0.3808, 2e-4);
  EXPECT_EQ(up.probes, 7);
  EXPECT_EQ(std::int64_t(up.probes) * 4 + up.extra_runs,
            56);  // every run but the scan probe at 1.0's first 4
  EXPECT_EQ(R.runs, 60);
  EXPECT_EQ(R.rounds, 8);
  for (int i : {2, 3, 4, 5, 6, 7, 10}) EXPECT_EQ(R.probes.at(i).size(), 8u) << "probe " << i;
  EXPECT_EQ(R.probes.at(0).size(), 4u);
}

TEST(Boundary, FindsSeveralCrossingsInOneColumnAndAMeasuresMean) {
  // mean_p is the inner value: it rises through 0.62 once, between 0.6 and 0.7
  BoundarySpec s = spec_of(std::string(kOneAxis) + "measure = \"mean_p\"\nlevel = 0.62\n");
  const BoundaryResult R = find_boundaries(s, synthetic(s, [](int, double) { return 2.0; }));
  ASSERT_EQ(R.crossings.size(), 1u);
  EXPECT_EQ(R.crossings[0].kind, "rise");
  EXPECT_NEAR(R.crossings[0].estimate, 0.62, 1e-12);
  // a stable band [0.25, 0.75): a lower and an upper limit in one column
  const BoundarySpec b = spec_of(
      "[model]\npreset = \"crawl\"\n[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 5}\n"
      "initial_states = 2\n[boundary]\nresolution = 0.05\n");
  const RoundRunner band = [&b](const std::vector<std::int64_t>& runs) {
    std::vector<analysis::RunMeasures> out;
    for (std::int64_t r : runs) {
      const double x = b.inner_value(int(r / b.grid.states));
      analysis::RunMeasures m;
      const bool stable = x >= 0.33 && x < 0.77;
      m.failure = stable ? analysis::Failure::none : analysis::Failure::stall;
      m.gait = stable ? analysis::Gait::crawl : analysis::Gait::unstable;
      out.push_back(m);
    }
    return out;
  };
  const BoundaryResult Rb = find_boundaries(b, band);
  ASSERT_GE(Rb.crossings.size(), 2u);
  EXPECT_EQ(Rb.crossings[0].kind, "lower");
  EXPECT_DOUBLE_EQ(Rb.crossings[0].bracket_lo, 0.3);
  EXPECT_DOUBLE_EQ(Rb.crossings[0].bracket_hi, 0.35);
  EXPECT_EQ(Rb.crossings[1].kind, "upper");
  EXPECT_DOUBLE_EQ(Rb.crossings[1].bracket_lo, 0.75);
  EXPECT_DOUBLE_EQ(Rb.crossings[1].bracket_hi, 0.8);
}

TEST(Boundary, EveryNumberMeasureOfTheRunMeasuresListCanBeSearched) {
  // push_work (once missing from a hand list) is the inner value: it rises through 0.62 once
  const BoundarySpec s = spec_of(std::string(kOneAxis) + "measure = \"push_work\"\nlevel = 0.62\n");
  const RoundRunner work = [&s](const std::vector<std::int64_t>& runs) {
    std::vector<analysis::RunMeasures> out;
    for (std::int64_t r : runs) {
      analysis::RunMeasures m;
      m.push_work = s.inner_value(int((r / s.grid.states) % s.inner_points()));
      out.push_back(m);
    }
    return out;
  };
  const BoundaryResult R = find_boundaries(s, work);
  ASSERT_EQ(R.crossings.size(), 1u);
  EXPECT_EQ(R.crossings[0].kind, "rise");
  EXPECT_NEAR(R.crossings[0].estimate, 0.62, 1e-12);
  // every double or int field is a word of boundary.measure, read back as that field
  analysis::RunMeasures m;
  m.pull_fraction = 0.25, m.x_total = 7.5, m.steps = 3;
  for (const char* name : {"pull_fraction", "x_total", "steps"}) {
    const BoundarySpec b = spec_of(std::string(kOneAxis) + "measure = \"" + name + "\"\nlevel = 2.0\n");
    EXPECT_EQ(to_string(b.settings.measure), name);
  }
  EXPECT_EQ(measure_value(m, spec_of(std::string(kOneAxis) + "measure = \"x_total\"\n").settings.measure),
            7.5);
  EXPECT_EQ(measure_value(m, spec_of(std::string(kOneAxis) + "measure = \"steps\"\n").settings.measure), 3.0);
  std::size_t fields = 0;
#define PODIA_X(...) ++fields;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  EXPECT_EQ(searchable_measures.size(), fields - 2);  // all but failure and gait
  // the failure clause and the gait are what measure = "limits" follows, not a mean
  for (const char* name : {"failure", "gait"})
    EXPECT_THROW(spec_of(std::string(kOneAxis) + "measure = \"" + name + "\"\n"), ConfigError) << name;
}

TEST(Boundary, SeedsAColumnFromItsNeighboursAndFallsBackToAScan) {
  // three mg columns; stable runs bounce from x = 0.1 + 0.2 mg and fail from 0.6 + 0.2 mg (+ a hair)
  const std::string doc =
      "[model]\npreset = \"crawl\"\n[sweep]\nmg = [0.5, 1.0, 1.5]\n"
      "fmax = {from = 0.0, to = 1.0, steps = 11}\ninitial_states = 2\n[boundary]\nresolution = 0.01\n";
  const BoundarySpec s = spec_of(doc);
  ASSERT_EQ(s.columns(), 3);
  auto thr = [](int, double mg) { return 0.6 + 0.2 * mg + 0.001; };
  auto bthr = [](double mg) { return 0.1 + 0.2 * mg + 0.001; };
  const BoundaryResult R = find_boundaries(s, synthetic(s, thr, nullptr, bthr));
  std::map<std::pair<std::string, int>, const Crossing*> at;
  for (const Crossing& x : R.crossings) at[{x.kind, x.column}] = &x;
  ASSERT_EQ(R.crossings.size(), 6u);
  const double up[] = {0.71, 0.81, 0.91}, tr[] = {0.21, 0.31, 0.41};
  for (int c = 0; c < 3; ++c) {
    ASSERT_TRUE(at.count({"upper", c}) && at.count({"transition", c})) << c;
    EXPECT_DOUBLE_EQ((at[{"upper", c}]->bracket_hi), up[c]);
    EXPECT_DOUBLE_EQ((at[{"transition", c}]->bracket_hi), tr[c]);
  }
  // column 0: the scan and two brackets 10 steps wide (midpoints +5, +2, +1 from the low end: 3 each);
  // column 1 was seeded from the estimates of columns 0 and 2 (0.205, 0.405; 0.705, 0.905),
  // interpolated (index 30.5, 80.5) -+ 2 steps: [0.28, 0.33] and [0.78, 0.83], 2 ends and 2
  // midpoints each (+2, then +1), no scan
  EXPECT_EQ(R.column_probes[0], 11 + 3 + 3);
  EXPECT_EQ(R.column_probes[1], 4 + 4);
  for (int i : {28, 33, 30, 31, 78, 83, 80, 81}) EXPECT_TRUE(R.probes.count(std::int64_t(1) * 101 + i)) << i;
  EXPECT_FALSE(R.probes.count(std::int64_t(1) * 101 + 100));  // its scan end (1.0) was never probed
  // a middle column unlike its neighbours (no crossing in range) fails its seeds and is scanned
  const BoundaryResult F =
      find_boundaries(s, synthetic(
                             s, [&](int k, double mg) { return mg == 1.0 ? 5.0 : thr(k, mg); }, nullptr,
                             [&](double mg) { return mg == 1.0 ? 5.0 : bthr(mg); }));
  int none1 = 0;
  for (const Crossing& x : F.crossings)
    none1 += x.column == 1 && (x.kind == "no_limit" || x.kind == "no_transition");
  EXPECT_EQ(none1, 2);
  EXPECT_TRUE(F.probes.count(std::int64_t(1) * 101 + 100));  // scanned after all
}

TEST(Boundary, ASeedOnOneSideOfTheLevelMovesThatWay) {
  // as above, but the middle column fails 0.08 later than its neighbours' line says
  const BoundarySpec s = spec_of(
      "[model]\npreset = \"crawl\"\n[sweep]\nmg = [0.5, 1.0, 1.5]\n"
      "fmax = {from = 0.0, to = 1.0, steps = 11}\ninitial_states = 2\n[boundary]\nresolution = 0.01\n");
  auto thr = [](int, double mg) { return 0.6 + 0.2 * mg + 0.001 + (mg == 1.0 ? 0.08 : 0.0); };
  const BoundaryResult R = find_boundaries(s, synthetic(s, thr));
  const Crossing* up = nullptr;
  for (const Crossing& x : R.crossings)
    if (x.column == 1 && x.kind == "upper") up = &x;
  ASSERT_NE(up, nullptr);
  // the seed [0.78, 0.83] is stable at both ends: it moves to [0.83, 0.88] (stable again), then
  // [0.88, 0.93], which holds; midpoints 0.90, 0.89: the crossing at 0.881 lies in [0.88, 0.89]
  EXPECT_DOUBLE_EQ(up->bracket_lo, 0.88);
  EXPECT_DOUBLE_EQ(up->bracket_hi, 0.89);
  EXPECT_EQ(up->probes, 2 + 2 + 2);
  EXPECT_EQ(R.column_probes[1], 6);
  EXPECT_FALSE(R.probes.count(std::int64_t(1) * 101 + 100));  // never scanned
}

TEST(Boundary, ColumnsBetweenAnchorsAreSeededLevelByLevel) {
  // 17 columns: anchors 0, 8, 16 are scanned; 4, then 2, 6, ..., then the odd ones are seeded
  const BoundarySpec s = spec_of(
      "[model]\npreset = \"crawl\"\n[sweep]\nmg = {from = 0.5, to = 2.1, steps = 17}\n"
      "fmax = {from = 0.0, to = 2.0, steps = 11}\ninitial_states = 1\n[boundary]\nresolution = 0.01\n");
  ASSERT_EQ(s.columns(), 17);
  // fails above 0.5 mg + 0.2 + a hair: on the grid, column c fails from 0.45 + 0.05 c (+ 0.01)
  const BoundaryResult R =
      find_boundaries(s, synthetic(s, [](int, double mg) { return 0.5 * mg + 0.2 + 0.001; }));
  int scanned = 0;
  for (int c = 0; c < 17; ++c) {
    const Crossing* up = nullptr;
    for (const Crossing& x : R.crossings)
      if (x.column == c && x.kind == "upper") up = &x;
    ASSERT_NE(up, nullptr) << c;
    const double mg = 0.5 + 0.1 * c;
    EXPECT_NEAR(up->bracket_lo, 0.5 * mg + 0.2, 1e-9) << c;  // the grid point just below the threshold
    scanned += R.probes.count(std::int64_t(c) * 201 + 200) > 0;
  }
  EXPECT_EQ(scanned, 3);       // only the anchors probed the scan's top end
  EXPECT_LT(R.runs, 17 * 11);  // fewer runs than one scan a column
}

TEST(Boundary, LineFitsAgainstTheOuterAxis) {
  const BoundarySpec s = spec_of(
      "[model]\npreset = \"crawl\"\n[sweep]\nmg = {from = 0.5, to = 2.5, steps = 5}\n"
      "fmax = {from = 0.0, to = 2.0, steps = 3}\ninitial_states = 1\n[boundary]\nresolution = 0.01\n");
  // fails from x = 0.5 mg + 0.2 (+ a hair): the estimate is the bracket's interpolation, 0.5 mg + 0.2 + 0.005
  const BoundaryResult R =
      find_boundaries(s, synthetic(s, [](int, double mg) { return 0.5 * mg + 0.2 + 0.001; }));
  ASSERT_EQ(R.fits.size(), 1u);
  EXPECT_EQ(R.fits[0].kind, "upper");
  EXPECT_NEAR(R.fits[0].curve.slope, 0.5, 1e-9);
  EXPECT_NEAR(R.fits[0].curve.intercept, 0.205, 1e-9);
  EXPECT_EQ(R.fits[0].curve.points, 5);
  EXPECT_LT(R.fits[0].slope_se, 1e-9);
}

TEST(Boundary, NoCrossingAnywhereIsAnError) {
  const BoundarySpec s = spec_of(kOneAxis);
  try {
    (void)find_boundaries(s, synthetic(s, [](int, double) { return 5.0; }));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no crossing of the failure fraction"), std::string::npos)
        << e.what();
  }
}

void expect_error(const std::string& doc, const std::string& names) {
  try {
    (void)spec_of(doc);
    FAIL() << "no error for " << doc;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(Boundary, BadDocumentsErrByName) {
  const std::string m = "[model]\npreset = \"crawl\"\n";
  expect_error(m + "[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n[boundary]\nlevel = 1.5\n",
               "boundary.level");
  expect_error(m + "[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n[boundary]\nmeasure = \"speed\"\n",
               "boundary.measure");
  expect_error(m + "[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n[boundary]\nstep = 1\n",
               "boundary.step");
  expect_error(m + "[sweep]\nseed = {from = 0, to = 10, steps = 3}\n", "sweep.seed");  // not continuous
  expect_error(m + "[sweep]\nfmax = [0.5, 1.0]\n", "sweep.fmax");                      // not a range
  expect_error(m + "[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n[boundary]\nresolution = 2.0\n",
               "boundary.resolution");
  expect_error(m + "[sweep]\nmg = [1.0]\ngamma = [50.0]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n",
               "sweep");
  // a level outside [0, 1] is fine for a measure's mean
  EXPECT_NO_THROW(spec_of(m + "[sweep]\nfmax = {from = 0.0, to = 1.0, steps = 3}\n[boundary]\nmeasure = "
                              "\"mean_speed\"\nlevel = 1.5\n"));
}

TEST(Boundary, ProbesEqualTheGridSweepsCellsBitForBit) {
  // a real search (t = 6) and the grid sweep at the same resolution: every probe run equals the
  // grid's run of the same number, and the search does not depend on threads or chunks
  const std::string model =
      "[model]\npreset = \"crawl\"\nt_end = 6.0\n[measure]\nmetric_from = 4.0\nmetric_to = 6.0\n"
      "spectrum_from = 3.0\nspectrum_to = 6.0\nstroke_from = 3.0\nstroke_to = 6.0\n";
  const BoundarySpec b = spec_of(model +
                                 "[sweep]\nfmax = {from = 0.2, to = 3.2, steps = 4}\ninitial_states = 3\n"
                                 "[boundary]\nresolution = 0.25\n");
  const SweepSpec grid = parse_sweep(
      parse_toml(model + "[sweep]\nfmax = {from = 0.2, to = 3.2, steps = 13}\ninitial_states = 3\n", "grid"));
  ASSERT_EQ(b.inner_points(), 13);
  std::vector<analysis::RunMeasures> all(std::size_t(grid.runs()));
  EngineOptions opt;
  opt.isa = best_isa();
  opt.threads = 2;
  run_ensemble(
      grid.engine(), opt, 0, grid.runs(), [&](std::int64_t r) { return grid.make(r); },
      [&](std::int64_t first, std::span<const analysis::RunMeasures> blk) {
        std::copy(blk.begin(), blk.end(), all.begin() + first);
      });
  auto search = [&](int threads, int chunk, std::vector<std::int64_t>& seen) {
    EngineOptions o = opt;
    o.threads = threads;
    o.chunk = chunk;
    std::vector<analysis::RunMeasures> got_all;
    const RoundRunner run = [&](const std::vector<std::int64_t>& runs) {
      std::vector<analysis::RunMeasures> out(runs.size());
      run_ensemble(
          b.grid.engine(), o, 0, std::int64_t(runs.size()),
          [&](std::int64_t i) { return b.grid.make(runs[std::size_t(i)]); },
          [&](std::int64_t first, std::span<const analysis::RunMeasures> blk) {
            std::copy(blk.begin(), blk.end(), out.begin() + first);
          });
      seen.insert(seen.end(), runs.begin(), runs.end());
      got_all.insert(got_all.end(), out.begin(), out.end());
      return out;
    };
    std::string text;
    try {
      for (const Crossing& x : find_boundaries(b, run).crossings)
        text += x.kind + " " + std::to_string(x.estimate) + "\n";
    } catch (const ConfigError& e) {
      text = e.what();  // no crossing at t = 6 is a result too; the runs still compare
    }
    return std::make_pair(text, got_all);
  };
  std::vector<std::int64_t> seen1, seen2;
  const auto [t1, m1] = search(1, 64, seen1);
  const auto [t2, m2] = search(2, 3, seen2);
  EXPECT_EQ(t1, t2);
  ASSERT_EQ(seen1, seen2);
  ASSERT_GT(seen1.size(), 12u);
  for (std::size_t i = 0; i < seen1.size(); ++i) {
    EXPECT_EQ(to_json(m1[i]).dump(), to_json(all[std::size_t(seen1[i])]).dump()) << "grid run " << seen1[i];
    EXPECT_EQ(to_json(m2[i]).dump(), to_json(m1[i]).dump());
  }
}

}  // namespace
}  // namespace podia
