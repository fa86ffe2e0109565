// Per-run measures on synthetic runs whose answers are worked out by hand.
#include "analysis/run_measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

namespace podia::analysis {
namespace {

constexpr int feet = 10;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Ten feet 0.1 rad apart (10 clusters, p = 0.2) or in two anti-phase clusters (p = 1).
std::vector<double> crawl_feet() {
  std::vector<double> th;
  for (int n = 0; n < feet; ++n) th.push_back(-0.45 + 0.1 * n);
  return th;
}
std::vector<double> bounce_feet() {
  std::vector<double> th;
  for (int n = 0; n < feet; ++n) th.push_back(n % 2 ? 0.5 : -0.5);
  return th;
}

struct State {
  double x, y, beta, W, clearance;
};

/// Feed samples t = i * 0.05 for t in [0, t_end] from `state(t)`.
void run(RunAccumulator& acc, const std::function<State(double)>& state, const std::vector<double>& theta,
         double t_end = 100) {
  const int n = static_cast<int>(std::lround(t_end / 0.05));
  for (int i = 0; i <= n; ++i) {
    const double t = i * 0.05;
    const State s = state(t);
    acc.sample(t, s.x, s.y, s.beta, s.W, theta, s.clearance);
  }
}

/// x = 0.5 t, W = 2 t, y = 1 + 0.1 sin(2 pi 0.4 t), beta = 0, clearance = 0.5.
State steady(double t) {
  return {0.5 * t, 1 + 0.1 * std::sin(2 * std::numbers::pi * 0.4 * t), 0.0, 2 * t, 0.5};
}

TEST(RunMeasures, SteadyCrawlCostsAndSpectrum) {
  RunAccumulator acc(feet, +1, Windows{});
  run(acc, steady, crawl_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.failure, Failure::none);
  EXPECT_TRUE(std::isnan(m.failure_time));
  EXPECT_EQ(m.gait, Gait::crawl);
  EXPECT_NEAR(m.x_displacement, 10.0, 1e-9);  // 0.5 * (100 - 80)
  EXPECT_NEAR(m.mean_speed, 0.5, 1e-9);
  EXPECT_NEAR(m.cost_of_transport, 4.0, 1e-9);          // dW / dx = 40 / 10
  EXPECT_NEAR(m.cost_of_locomotion, 2.0 / 10.0, 1e-9);  // (40 / 20) / 10
  EXPECT_NEAR(m.mean_height, 1.0, 1e-3);                // 8 whole periods in the window
  EXPECT_NEAR(m.mean_p, 0.2, 1e-12);
  EXPECT_NEAR(m.frequency, 0.4, 0.004);
  EXPECT_GT(m.peak_share, 0.9);
  EXPECT_NEAR(m.y_std, 0.1 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(m.band_amplitude, 0.1, 0.005);
  EXPECT_DOUBLE_EQ(m.max_abs_beta, 0.0);
  EXPECT_DOUBLE_EQ(m.min_clearance, 0.5);
  EXPECT_EQ(m.steps, 0);
  EXPECT_EQ(m.strokes, 0);
  EXPECT_TRUE(std::isnan(m.mean_stroke));
}

TEST(RunMeasures, ShorterWindowChangesLocomotionCostButNotTransportCost) {
  Windows w;
  w.metric_from = 90;  // 10 time units, 5 length units, 20 work
  RunAccumulator acc(feet, +1, w);
  run(acc, steady, crawl_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_NEAR(m.cost_of_transport, 4.0, 1e-9);
  EXPECT_NEAR(m.cost_of_locomotion, 2.0 / 5.0, 1e-9);
}

TEST(RunMeasures, DirectionMinusOneMeasuresSpeedAlongE) {
  RunAccumulator acc(feet, -1, Windows{});
  run(
      acc,
      [](double t) {
        return State{-0.5 * t, 1.0, 0.0, 2 * t, 0.5};
      },
      crawl_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_NEAR(m.x_displacement, -10.0, 1e-9);
  EXPECT_NEAR(m.mean_speed, 0.5, 1e-9);
  EXPECT_NEAR(m.cost_of_transport, 4.0, 1e-9);
  EXPECT_EQ(m.gait, Gait::crawl);
}

TEST(RunMeasures, TwoClustersBounce) {
  RunAccumulator acc(feet, +1, Windows{});
  run(acc, steady, bounce_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_DOUBLE_EQ(m.mean_p, 1.0);
  EXPECT_EQ(m.gait, Gait::bounce);
  // The threshold is a parameter (its edge is RuleEdges... below, on an exact mean).
  RunAccumulator crawl(feet, +1, Windows{});
  run(crawl, steady, crawl_feet());
  EXPECT_EQ(crawl.finish(Failure::none, nan, Rule{.bounce_p = 0.19}).gait, Gait::bounce);
  EXPECT_EQ(crawl.finish(Failure::none, nan, Rule{.bounce_p = 0.21}).gait, Gait::crawl);
}

// ---- each rule's threshold, exactly at the threshold ----------------------------------------
// The inputs are binary fractions, so every mean is exact: p = 2 / 8 = 0.25 in every sample
// (eight feet 0.25 rad apart, eight clusters), x = 0.25 t (0.25 t1 - 0.25 t0 = 0.25 (t1 - t0)
// exactly, so the mean speed is 0.25 to the bit), |beta| = 0.25. A mean of 0.1 + 0.1 + ...
// (ten clusters, p = 0.2) is 0.20000000000000148 and cannot tell `>=` from `>`.

constexpr int eight = 8;
std::vector<double> eight_clusters() {  // gaps 0.25 > pi/50: p = 2 / 8
  std::vector<double> th;
  for (int n = 0; n < eight; ++n) th.push_back(-1.0 + 0.25 * n);
  return th;
}
State quarter_speed(double t) { return {0.25 * t, 1.0, 0.25, t, 0.5}; }

TEST(RuleEdges, TheInputsGiveExactMeans) {
  RunAccumulator acc(eight, +1, Windows{});
  run(acc, quarter_speed, eight_clusters());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.mean_p, 0.25);      // exactly, not near
  EXPECT_EQ(m.mean_speed, 0.25);  // exactly
  EXPECT_EQ(m.max_abs_beta, 0.25);
}

TEST(RuleEdges, AMeanPEqualToBouncePIsABounce) {
  RunAccumulator acc(eight, +1, Windows{});
  run(acc, quarter_speed, eight_clusters());
  EXPECT_EQ(acc.finish(Failure::none, nan, Rule{.bounce_p = 0.25}).gait, Gait::bounce);  // ">="
  EXPECT_EQ(acc.finish(Failure::none, nan, Rule{.bounce_p = std::nextafter(0.25, 1.0)}).gait, Gait::crawl);
}

TEST(RuleEdges, ASpeedEqualToStallSpeedIsNoStall) {
  RunAccumulator acc(eight, +1, Windows{});
  run(acc, quarter_speed, eight_clusters());
  const RunMeasures at = acc.finish(Failure::none, nan, Rule{.stall_speed = 0.25});
  EXPECT_EQ(at.failure, Failure::none);  // "below stall_speed" stalls; equal does not
  EXPECT_EQ(at.gait, Gait::crawl);
  EXPECT_EQ(acc.finish(Failure::none, nan, Rule{.stall_speed = std::nextafter(0.25, 1.0)}).failure,
            Failure::stall);
}

TEST(RuleEdges, ATiltEqualToBetaMaxIsNoTilt) {
  RunAccumulator at(eight, +1, Windows{}, 0.25), below(eight, +1, Windows{}, std::nextafter(0.25, 0.0));
  run(at, quarter_speed, eight_clusters());
  run(below, quarter_speed, eight_clusters());
  EXPECT_EQ(at.finish(Failure::none, nan, Rule{.beta_max = 0.25}).failure, Failure::none);  // "> beta_max"
  const RunMeasures m = below.finish(Failure::none, nan, Rule{.beta_max = std::nextafter(0.25, 0.0)});
  EXPECT_EQ(m.failure, Failure::tilt);
  EXPECT_EQ(m.failure_time, 0.0);  // the first sample
}

TEST(RuleEdges, AClearanceOfExactlyZeroIsATouch) {
  const auto at_height = [](double c) {
    return [c](double t) { return State{0.25 * t, 1.0, 0.0, t, t < 60 ? 0.5 : c}; };
  };
  RunAccumulator zero(eight, +1, Windows{}), tiny(eight, +1, Windows{});
  run(zero, at_height(0.0), eight_clusters());
  run(tiny, at_height(std::numeric_limits<double>::denorm_min()), eight_clusters());
  const RunMeasures m = zero.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.failure, Failure::touch);  // "height <= 0"
  EXPECT_EQ(m.failure_time, 60.0);
  EXPECT_EQ(tiny.finish(Failure::none, nan, Rule{}).failure, Failure::none);
}

// ---- measure.order_eps reaches the reducer ---------------------------------------------------

TEST(RunMeasures, TheOrderParametersGapIsTheWindowsOrderEps) {
  // Eight feet 0.25 apart: eight clusters at the default eps (pi/50), one at eps = 0.25 (a gap
  // equal to eps joins) and so p = 1 (2 / 1, capped). A reducer that kept the default gap
  // (reduce_config not copying order_eps) reports 0.25 for both.
  Windows w;
  w.order_eps = 0.25;
  EXPECT_EQ(reduce_config(w, Rule{}).order_eps, 0.25);
  RunAccumulator wide(eight, +1, w), narrow(eight, +1, Windows{});
  run(wide, quarter_speed, eight_clusters());
  run(narrow, quarter_speed, eight_clusters());
  EXPECT_EQ(wide.finish(Failure::none, nan, Rule{}).mean_p, 1.0);
  EXPECT_EQ(narrow.finish(Failure::none, nan, Rule{}).mean_p, 0.25);
  // and the gait follows: a bounce at the wide gap, a crawl at the default
  EXPECT_EQ(wide.finish(Failure::none, nan, Rule{}).gait, Gait::bounce);
  EXPECT_EQ(narrow.finish(Failure::none, nan, Rule{}).gait, Gait::crawl);
}

TEST(RunMeasures, DetachedFeetAreLeftOutOfP) {
  auto theta = bounce_feet();
  theta[0] = theta[3] = nan;
  RunAccumulator acc(feet, +1, Windows{});
  run(acc, steady, theta);
  EXPECT_DOUBLE_EQ(acc.finish(Failure::none, nan, Rule{}).mean_p, 1.0);
}

TEST(RunMeasures, SlowRunStalls) {
  RunAccumulator acc(feet, +1, Windows{});
  run(
      acc,
      [](double t) {
        return State{0.01 * t, 1.0, 0.0, t, 0.5};
      },
      crawl_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.failure, Failure::stall);
  EXPECT_DOUBLE_EQ(m.failure_time, 100.0);
  EXPECT_EQ(m.gait, Gait::unstable);
  EXPECT_NEAR(m.mean_speed, 0.01, 1e-9);  // the measures themselves stand
  // Below a lower stall threshold it is a crawl.
  EXPECT_EQ(acc.finish(Failure::none, nan, Rule{.stall_speed = 0.005}).gait, Gait::crawl);
}

TEST(RunMeasures, BackwardsRunStalls) {
  RunAccumulator acc(feet, +1, Windows{});
  run(
      acc,
      [](double t) {
        return State{-0.5 * t, 1.0, 0.0, t, 0.5};
      },
      crawl_feet());
  EXPECT_EQ(acc.finish(Failure::none, nan, Rule{}).failure, Failure::stall);
}

TEST(RunMeasures, TiltFromSamplesAtFirstSampleAboveBetaMax) {
  RunAccumulator acc(feet, +1, Windows{});
  // |beta| = 0.0101 t passes 0.5 at t = 49.505: first sample above is t = 49.55.
  run(
      acc,
      [](double t) {
        return State{0.5 * t, 1.0, -0.0101 * t, 2 * t, 0.5};
      },
      crawl_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.failure, Failure::tilt);
  EXPECT_NEAR(m.failure_time, 49.55, 1e-9);
  EXPECT_EQ(m.gait, Gait::unstable);
  EXPECT_NEAR(m.max_abs_beta, 1.01, 1e-9);
  EXPECT_TRUE(std::isnan(m.mean_speed));  // failed before every window ended
  EXPECT_TRUE(std::isnan(m.frequency));
  // The same samples reduced for beta_max = 0.75 tilt later; for beta_max = 2, never. (The
  // reducer takes beta_max up front: a GPU thread keeps no record to judge it later.)
  RunAccumulator acc75(feet, +1, Windows{}, 0.75), acc2(feet, +1, Windows{}, 2.0);
  for (RunAccumulator* a : {&acc75, &acc2})
    run(
        *a,
        [](double t) {
          return State{0.5 * t, 1.0, -0.0101 * t, 2 * t, 0.5};
        },
        crawl_feet());
  const RunMeasures later = acc75.finish(Failure::none, nan, Rule{.beta_max = 0.75});
  EXPECT_EQ(later.failure, Failure::tilt);
  EXPECT_NEAR(later.failure_time, 74.3, 1e-9);  // 0.75 / 0.0101 = 74.257
  const RunMeasures none = acc2.finish(Failure::none, nan, Rule{.beta_max = 2});
  EXPECT_EQ(none.failure, Failure::none);
  EXPECT_EQ(none.gait, Gait::crawl);
}

TEST(RunMeasures, KernelFailureBeforeWindowEndLeavesWindowMeasuresNaN) {
  RunAccumulator acc(feet, +1, Windows{});
  run(acc, steady, crawl_feet(), 90.0);  // the kernel stopped the run at 90
  const RunMeasures m = acc.finish(Failure::touch, 90.02, Rule{});
  EXPECT_EQ(m.failure, Failure::touch);
  EXPECT_DOUBLE_EQ(m.failure_time, 90.02);
  EXPECT_EQ(m.gait, Gait::unstable);
  EXPECT_TRUE(std::isnan(m.mean_speed));
  EXPECT_TRUE(std::isnan(m.cost_of_transport));
  EXPECT_TRUE(std::isnan(m.mean_p));
  EXPECT_TRUE(std::isnan(m.frequency));
  EXPECT_DOUBLE_EQ(m.min_clearance, 0.5);  // whole-run measures stand
}

TEST(RunMeasures, KernelFailureAfterTheWindowKeepsMeasuresButIsUnstable) {
  RunAccumulator acc(feet, +1, Windows{});
  run(acc, steady, crawl_feet());
  const RunMeasures m = acc.finish(Failure::tilt, 100.0, Rule{});
  EXPECT_EQ(m.failure, Failure::tilt);
  EXPECT_EQ(m.gait, Gait::unstable);
  EXPECT_NEAR(m.mean_speed, 0.5, 1e-9);
}

TEST(RunMeasures, RunShorterThanWindowHasNoVerdict) {
  RunAccumulator acc(feet, +1, Windows{});
  run(acc, steady, crawl_feet(), 95.0);
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.failure, Failure::none);
  EXPECT_EQ(m.gait, Gait::unstable);
  EXPECT_TRUE(std::isnan(m.mean_speed));
}

TEST(RunMeasures, SampleBackstopsAndEarliestFailureWins) {
  {  // clearance reaching 0 at t = 60 is clause (b)
    RunAccumulator acc(feet, +1, Windows{});
    run(
        acc,
        [](double t) {
          return State{0.5 * t, 1.0, 0.0, t, t < 60 ? 0.5 : 0.0};
        },
        crawl_feet());
    const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
    EXPECT_EQ(m.failure, Failure::touch);
    EXPECT_NEAR(m.failure_time, 60.0, 1e-9);
    EXPECT_DOUBLE_EQ(m.min_clearance, 0.0);
  }
  {  // a NaN y at t = 70 is clause (a), earlier than the kernel's tilt at 95
    RunAccumulator acc(feet, +1, Windows{});
    run(
        acc,
        [](double t) {
          return State{0.5 * t, t < 70 ? 1.0 : nan, 0.0, t, 0.5};
        },
        crawl_feet());
    const RunMeasures m = acc.finish(Failure::tilt, 95.0, Rule{});
    EXPECT_EQ(m.failure, Failure::nonfinite);
    EXPECT_NEAR(m.failure_time, 70.0, 1e-9);
  }
  {  // a touch event counts as clause (b) too
    RunAccumulator acc(feet, +1, Windows{});
    run(acc, steady, crawl_feet());
    acc.event(42.0, 3, EventKind::touch);
    const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
    EXPECT_EQ(m.failure, Failure::touch);
    EXPECT_DOUBLE_EQ(m.failure_time, 42.0);
  }
}

/// Two feet; samples to t = 100 with the events given, in time order, interleaved.
RunMeasures strokes_run(RunAccumulator& acc, const std::vector<std::tuple<double, int, EventKind>>& events) {
  const std::vector<double> theta{0.1, -0.1};
  std::size_t e = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 0.05;
    while (e < events.size() && std::get<0>(events[e]) <= t + 1e-12) {
      acc.event(std::get<0>(events[e]), std::get<1>(events[e]), std::get<2>(events[e]));
      ++e;
    }
    acc.sample(t, 0.5 * t, 1.0, 0.0, t, theta, 0.5);
  }
  return acc.finish(Failure::none, nan, Rule{});
}

TEST(RunMeasures, PowerStrokesInsideTheWindowOnly) {
  using K = EventKind;
  const std::vector<std::tuple<double, int, EventKind>> events{
      {10, 0, K::detach},  // partial first stroke (attached since t = 0): never counts
      {12, 0, K::attach}, {13, 0, K::push},   {20, 0, K::detach},   // before the window
      {48, 0, K::attach}, {50, 1, K::attach},                       // foot 1's first event
      {52, 1, K::detach},                                           // 2: starts on the edge
      {53, 0, K::detach},                                           // crosses the start
      {55, 0, K::attach}, {56, 0, K::pull},   {58, 0, K::detach},   // 3
      {60, 0, K::attach}, {64, 0, K::detach},                       // 4
      {95, 1, K::attach}, {97, 0, K::attach}, {100, 1, K::detach},  // 5: ends on the edge
  };  // foot 0's stroke from 97 never ends: not counted
  RunAccumulator acc(2, +1, Windows{});
  const RunMeasures m = strokes_run(acc, events);
  EXPECT_EQ(m.strokes, 4);
  EXPECT_DOUBLE_EQ(m.mean_stroke, (2.0 + 3.0 + 4.0 + 5.0) / 4);
  EXPECT_EQ(m.steps, 7);  // every detach: 10, 20, 52, 53, 58, 64, 100
}

TEST(RunMeasures, PartialFirstStrokeNeverCounts) {
  using K = EventKind;
  Windows w;
  w.stroke_from = 0;  // the window covers the start, yet the first stroke is partial
  RunAccumulator acc(2, +1, w);
  const RunMeasures m = strokes_run(acc, {{5, 0, K::detach}, {6, 0, K::attach}, {9, 0, K::detach}});
  EXPECT_EQ(m.strokes, 1);
  EXPECT_DOUBLE_EQ(m.mean_stroke, 3.0);
  EXPECT_EQ(m.steps, 2);
}

TEST(RunMeasures, ResetReusesTheAccumulator) {
  RunAccumulator acc(feet, +1, Windows{});
  run(
      acc,
      [](double t) {
        return State{0.01 * t, 1.0, 0.9, t, 0.5};
      },
      bounce_feet());
  acc.event(3.0, 0, EventKind::detach);
  acc.reset();
  run(acc, steady, crawl_feet());
  const RunMeasures m = acc.finish(Failure::none, nan, Rule{});
  EXPECT_EQ(m.gait, Gait::crawl);
  EXPECT_DOUBLE_EQ(m.max_abs_beta, 0.0);
  EXPECT_EQ(m.steps, 0);
  EXPECT_NEAR(m.mean_speed, 0.5, 1e-9);
}

TEST(Rule, NamesAndJson) {
  EXPECT_EQ(to_string(Failure::stall), "stall");
  EXPECT_EQ(to_string(Failure::nonfinite), "nonfinite");
  EXPECT_EQ(to_string(Gait::bounce), "bounce");
  const nlohmann::json w = to_json(Windows{});
  EXPECT_DOUBLE_EQ(w.at("metric_from").get<double>(), 80.0);
  EXPECT_DOUBLE_EQ(w.at("spectrum_from").get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(w.at("sample_dt").get<double>(), 0.05);
  const nlohmann::json r = to_json(Rule{});
  EXPECT_DOUBLE_EQ(r.at("stall_speed").get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(r.at("beta_max").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(r.at("bounce_p").get<double>(), 0.8);
  // Round trip through nlohmann's hooks; missing keys keep their defaults.
  const Rule back = nlohmann::json{{"beta_max", 0.3}}.get<Rule>();
  EXPECT_DOUBLE_EQ(back.beta_max, 0.3);
  EXPECT_DOUBLE_EQ(back.bounce_p, 0.8);
  nlohmann::json j = Windows{.metric_from = 70};
  EXPECT_DOUBLE_EQ(j.get<Windows>().metric_from, 70.0);
  // Run measures name their verdict and write NaN as null.
  const nlohmann::json m = to_json(RunMeasures{});
  EXPECT_EQ(m.at("gait"), "unstable");
  EXPECT_TRUE(m.at("mean_p").is_null());
}

TEST(RunMeasures, JsonHasEveryFieldOfTheList) {
  RunMeasures m;
  m.failure = Failure::stall;
  m.mean_speed = 0.01;
  m.steps = 3;
  const nlohmann::json j = to_json(m);
  EXPECT_EQ(int(j.size()), run_measure_fields);
#define PODIA_X(type, name, init, meaning) EXPECT_TRUE(j.contains(#name)) << #name;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  EXPECT_EQ(j["failure"], "stall");
  EXPECT_EQ(j["gait"], "unstable");
  EXPECT_EQ(j["mean_speed"], 0.01);
  EXPECT_TRUE(j["mean_p"].is_null());  // NaN
  EXPECT_EQ(j["steps"], 3);
}

}  // namespace
}  // namespace podia::analysis
