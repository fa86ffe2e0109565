// The per-run reducer every backend runs (analysis/run_totals.hpp), fed by hand with answers
// worked out by hand: the samples' clauses, the windows' first and last samples, strokes, the
// spectrum's room.
#include "analysis/run_totals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace podia::analysis {
namespace {

/// A reducer with its storage, as RunAccumulator and a GPU thread each own one.
struct Reducer {
  ReduceConfig w;
  RunTotals r;
  std::vector<double> theta, sort, spectrum, attach;
  Reducer(int feet, ReduceConfig cfg)
      : w(cfg),
        theta(std::size_t(feet), 0.0),
        sort(std::size_t(feet)),
        spectrum(std::size_t(cfg.spectrum_cap)),
        attach(std::size_t(feet), nan_value()) {
    reset(r);
  }
  void sample(double t, double x, double y, double beta, double clearance) {
    reduce_sample(r, w, t, x, y, beta, 2 * t, {theta.data(), 1}, {sort.data(), 1}, int(theta.size()),
                  clearance, {spectrum.data(), 1});
  }
  void event(double t, int foot, EventKind k) { reduce_event(r, w, {attach.data(), 1}, t, foot, k); }
};

ReduceConfig windows(int spectrum_cap = 100) {
  ReduceConfig w;
  w.metric_from = 2, w.metric_to = 4;
  w.spectrum_from = 1, w.spectrum_to = 4;
  w.stroke_from = 1, w.stroke_to = 4;
  w.beta_max = 0.5;
  w.spectrum_cap = spectrum_cap;
  return w;
}

TEST(RunTotals, ResetGivesNaNTimesAndZeroSums) {
  RunTotals r;
  reset(r);
  EXPECT_TRUE(std::isnan(r.last_t) && std::isnan(r.tilt_time) && std::isnan(r.m_t0) && std::isnan(r.spec_t1));
  EXPECT_EQ(r.y_sum, 0.0);
  EXPECT_EQ(r.steps + r.metric_n + r.p_n + r.spec_n + r.strokes, 0);
}

TEST(RunTotals, TiltTimeIsTheFirstSampleAboveBetaMax) {
  Reducer red(2, windows());
  const double beta[] = {0.1, -0.3, 0.2, -0.6, 0.7, 0.55};
  for (int i = 0; i < 6; ++i) red.sample(i * 0.5, 0, 1, beta[i], 1);
  EXPECT_EQ(red.r.tilt_time, 1.5);  // |-0.6| at t = 1.5 is the first above 0.5
  EXPECT_EQ(red.r.max_abs_beta, 0.7);
  EXPECT_EQ(red.r.last_t, 2.5);
  EXPECT_TRUE(std::isnan(red.r.touch_time));
}

TEST(RunTotals, NonFiniteSampleMarksClauseAAndIsOtherwiseIgnored) {
  Reducer red(2, windows());
  red.sample(2.0, 1.0, 1.0, 0.0, 0.3);
  red.sample(2.5, std::nan(""), 1.0, 0.0, 0.3);
  red.sample(3.0, 2.0, 1.0, 0.0, -0.1);  // clearance <= 0: clause (b)
  EXPECT_EQ(red.r.nonfinite_time, 2.5);
  EXPECT_EQ(red.r.touch_time, 3.0);
  EXPECT_EQ(red.r.last_t, 3.0);
  EXPECT_EQ(red.r.metric_n, 2);  // t = 2 and t = 3
  EXPECT_EQ(red.r.m_x0, 1.0);
  EXPECT_EQ(red.r.m_x1, 2.0);
  EXPECT_EQ(red.r.m_W1, 6.0);
  EXPECT_EQ(red.r.min_clearance, -0.1);
}

TEST(RunTotals, WindowsKeepFirstAndLastSampleAndSums) {
  Reducer red(4, windows());
  red.theta = {-0.5, 0.5, -0.5, 0.5};  // two clusters: p = 1
  for (int i = 0; i <= 10; ++i) red.sample(i * 0.5, 0.1 * i, 1.0 + i, 0.0, 1.0);
  // metric window [2, 4]: t = 2, 2.5, 3, 3.5, 4 (i = 4..8), y = 5..9
  EXPECT_EQ(red.r.metric_n, 5);
  EXPECT_EQ(red.r.m_t0, 2.0);
  EXPECT_EQ(red.r.m_t1, 4.0);
  EXPECT_EQ(red.r.y_sum, 35.0);
  EXPECT_EQ(red.r.p_sum, 5.0);
  EXPECT_EQ(red.r.p_n, 5);
  // spectrum window [1, 4]: i = 2..8, y = 3..9 in order
  EXPECT_EQ(red.r.spec_n, 7);
  EXPECT_EQ(red.r.spec_t0, 1.0);
  EXPECT_EQ(red.spectrum[0], 3.0);
  EXPECT_EQ(red.spectrum[6], 9.0);
}

TEST(RunTotals, SpectrumCountsPastItsRoomButStoresOnlyThat) {
  Reducer red(1, windows(3));
  red.spectrum.assign(4, -1.0);  // one guard cell past the room
  for (int i = 0; i <= 10; ++i) red.sample(i * 0.5, 0, 1.0 + i, 0.0, 1.0);
  EXPECT_EQ(red.r.spec_n, 7);
  EXPECT_EQ(red.spectrum[2], 5.0);
  EXPECT_EQ(red.spectrum[3], -1.0);
}

TEST(RunTotals, DetachedFeetDoNotCountAndAllDetachedGivesNoP) {
  Reducer red(3, windows());
  red.theta = {std::nan(""), std::nan(""), std::nan("")};
  red.sample(3.0, 0, 1, 0, 1);
  EXPECT_EQ(red.r.metric_n, 1);
  EXPECT_EQ(red.r.p_n, 0);
  red.theta = {0.1, std::nan(""), 0.9};  // two clusters of the attached feet: p = 1
  red.sample(3.5, 0, 1, 0, 1);
  EXPECT_EQ(red.r.p_sum, 1.0);
}

TEST(RunTotals, StrokesStartAndEndInsideTheirWindow) {
  Reducer red(2, windows());
  red.event(0.5, 0, EventKind::detach);  // the first, partial stroke: a step, no stroke
  red.event(0.8, 0, EventKind::attach);  // starts before stroke_from = 1
  red.event(1.2, 0, EventKind::detach);
  red.event(1.5, 1, EventKind::attach);
  red.event(2.25, 1, EventKind::detach);  // 0.75
  red.event(2.5, 0, EventKind::attach);
  red.event(3.5, 0, EventKind::detach);  // 1.0
  red.event(3.8, 1, EventKind::attach);
  red.event(4.2, 1, EventKind::detach);  // ends after stroke_to = 4
  red.event(3.9, 0, EventKind::push);    // ignored
  EXPECT_EQ(red.r.steps, 5);
  EXPECT_EQ(red.r.strokes, 2);
  EXPECT_EQ(red.r.stroke_sum, 1.75);
  red.event(4.5, 0, EventKind::touch);
  EXPECT_EQ(red.r.touch_time, 4.5);
}

TEST(RunTotals, PushAndPullWorkAreTrapezoidIntegralsOverTheMetricWindow) {
  // metric window [2, 4], samples every 0.5 from t = 0: push power 1 + t, pull power 3 t^0
  // (constant 3), pulling share t / 10. Inside the window: t = 2, 2.5, 3, 3.5, 4.
  Reducer red(2, windows());
  for (int i = 0; i <= 8; ++i) {
    const double t = 0.5 * i;
    reduce_sample(red.r, red.w, t, 0, 1, 0, 2 * t, {red.theta.data(), 1}, {red.sort.data(), 1}, 2, 1,
                  {red.spectrum.data(), 1}, 1 + t, 3.0, t / 10);
  }
  EXPECT_NEAR(red.r.push_work, 2.0 + 0.5 * (16 - 4), 1e-12);  // int_2^4 (1 + t) dt, exact for a line
  EXPECT_NEAR(red.r.pull_work, 6.0, 1e-12);
  EXPECT_NEAR(red.r.pull_sum / red.r.metric_n, 0.3, 1e-12);  // mean of t / 10 over 2 .. 4
}

}  // namespace
}  // namespace podia::analysis
