// kernels/control.hpp: the control law's mode, planting a foot along the swing ray, and each
// event applied to one foot (detach with and without a recovery duration, switch, touch).
#include "kernels/control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support.hpp"

namespace podia {
namespace {

const double tan30 = std::tan(std::numbers::pi / 6);

TEST(Control, ModeByLawPullsAFootAheadAndPushesOneBehind) {
  Model m;
  LaneParams<double> p = test::params_of(m);  // e = +1
  // v.x = P.x - G.x < 0: ground point ahead in +x -> pull
  EXPECT_EQ(mode_by_law(p, -0.3), -1.0);
  EXPECT_EQ(mode_by_law(p, 0.3), 1.0);
  EXPECT_EQ(mode_by_law(p, 0.0), 1.0);
  m.direction = -1;
  p = test::params_of(m);  // e = -1: "ahead" is -x
  EXPECT_EQ(mode_by_law(p, 0.3), -1.0);
  EXPECT_EQ(mode_by_law(p, -0.3), 1.0);
}

/// One detached foot of a point mass whose body point is (px, py).
struct OneFoot {
  Model m;
  BatchStorage<double> b{1};
  FootGeometry<double> g{};
  test::Recorder rec;
  OneFoot(double px, double py, double e) {
    m.feet = 1;
    m.spacing = 0;
    m.direction = e;
    b.att[0] = 0;
    b.mode[0] = 1;
    b.fmax[0] = 1;
    b.gx[0] = 42;  // stale ground point of the last stroke
    b.gy[0] = 7;
    g = foot_geometry(px, py, 1.0, 0.0, 0.0, b.gx[0], b.gy[0]);
  }
};

TEST(Control, TryAttachPlantsWhereTheSwingRayLands) {
  for (double e : {1.0, -1.0}) {
    OneFoot c(0.3, 1.2, e);
    try_attach(test::params_of(c.m), 0, c.b.view(), FlatTerrain{}, c.g, true, 2.5, c.rec);
    // l+ = 1.2 / cos(pi/6), G = (0.3 + e l+ sin(pi/6), 0) = (0.3 + e 1.2 tan(pi/6), 0)
    EXPECT_NEAR(c.b.gx[0], 0.3 + e * 1.2 * tan30, 1e-14);
    EXPECT_NEAR(c.b.gy[0], 0.0, 1e-14);
    EXPECT_EQ(c.b.att[0], 1.0);
    EXPECT_EQ(c.b.mode[0], -1.0);  // planted ahead: pulls
    ASSERT_EQ(c.rec.events.size(), 2u);
    EXPECT_EQ(c.rec.events[0].kind, EventKind::attach);
    EXPECT_EQ(c.rec.events[1].kind, EventKind::pull);  // the mode changed from push
    EXPECT_EQ(c.rec.events[0].t, 2.5);
  }
}

TEST(Control, TryAttachLeavesTheFootDetachedWhenTheRayIsTooLong) {
  // Above l_max cos(Delta_theta) = 1.732 the ray is longer than l_max = 2.
  OneFoot c(0.0, 1.8, 1.0);
  try_attach(test::params_of(c.m), 0, c.b.view(), FlatTerrain{}, c.g, true, 1.0, c.rec);
  EXPECT_EQ(c.b.att[0], 0.0);
  EXPECT_EQ(c.b.gx[0], 42.0);
  EXPECT_TRUE(c.rec.events.empty());
  // just below the bound it lands, at s ~ l_max
  OneFoot d(0.0, 1.73, 1.0);
  try_attach(test::params_of(d.m), 0, d.b.view(), FlatTerrain{}, d.g, true, 1.0, d.rec);
  EXPECT_EQ(d.b.att[0], 1.0);
}

/// An attached pushing foot under a point mass at (0, 1.5), ground point (-1.2, 0): l = 1.92.
struct Planted {
  Model m;
  BatchStorage<double> b{1};
  test::Recorder rec;
  explicit Planted(double tau) {
    m.feet = 1;
    m.spacing = 0;
    m.tau = tau;
    b.att[0] = 1;
    b.mode[0] = 1;
    b.fmax[0] = 1;
    b.gx[0] = -1.2;
    b.gy[0] = 0;
    b.lanes.body = {0.0, 1.5, 0.0, 0.3, 0.0, 0.0, 0.0};
    b.lanes.t = 3.0;
    b.lanes.alive = 1;
    b.lanes.fail = 0;
  }
  void apply(bool A, bool B, bool C) {
    apply_foot_events(test::params_of(m), 0, 1, b.view(), FlatTerrain{}, b.lanes, 1.0, 0.0, A, B, C, rec);
  }
};

TEST(Control, DetachWithRecoveryDurationWaitsTau) {
  Planted c(0.5);
  c.apply(true, false, false);
  EXPECT_EQ(c.b.att[0], 0.0);
  EXPECT_EQ(c.b.ready[0], 3.5);  // t + tau
  ASSERT_EQ(c.rec.events.size(), 1u);
  EXPECT_EQ(c.rec.events[0].kind, EventKind::detach);
  // Firing A again before t + tau (a detached foot's A) must not attach it.
  c.b.lanes.t = 3.2;
  c.apply(true, false, false);
  EXPECT_EQ(c.b.att[0], 0.0);
  EXPECT_EQ(c.rec.events.size(), 1u);
  // At t + tau it attaches along the swing ray.
  c.b.lanes.t = 3.5;
  c.apply(true, false, false);
  EXPECT_EQ(c.b.att[0], 1.0);
  EXPECT_NEAR(c.b.gx[0], 1.5 * tan30, 1e-14);
  EXPECT_EQ(c.rec.events[1].kind, EventKind::attach);
  EXPECT_EQ(c.rec.events[1].t, 3.5);
}

TEST(Control, DetachWithZeroTauReattachesAtOnce) {
  Planted c(0.0);
  c.apply(true, false, false);
  EXPECT_EQ(c.b.att[0], 1.0);
  EXPECT_NEAR(c.b.gx[0], 1.5 * tan30, 1e-14);  // G = (x + y tan(pi/6), 0)
  EXPECT_NEAR(c.b.gy[0], 0.0, 1e-14);
  EXPECT_EQ(c.b.mode[0], -1.0);
  ASSERT_EQ(c.rec.events.size(), 3u);
  EXPECT_EQ(c.rec.events[0].kind, EventKind::detach);
  EXPECT_EQ(c.rec.events[1].kind, EventKind::attach);
  EXPECT_EQ(c.rec.events[2].kind, EventKind::pull);
}

TEST(Control, SwitchFlipsTheMode) {
  Planted c(0.0);
  c.apply(false, true, false);
  EXPECT_EQ(c.b.mode[0], -1.0);
  EXPECT_EQ(c.b.att[0], 1.0);
  EXPECT_EQ(c.b.gx[0], -1.2);
  ASSERT_EQ(c.rec.events.size(), 1u);
  EXPECT_EQ(c.rec.events[0].kind, EventKind::pull);
  c.apply(false, true, false);
  EXPECT_EQ(c.b.mode[0], 1.0);
  EXPECT_EQ(c.rec.events[1].kind, EventKind::push);
}

TEST(Control, TouchFailsAndFreezesTheLane) {
  Planted c(0.0);
  c.apply(true, true, true);  // touch wins over the others
  EXPECT_EQ(c.b.lanes.fail, double(fail_touch));
  EXPECT_EQ(c.b.lanes.fail_time, 3.0);
  EXPECT_EQ(c.b.lanes.alive, 0.0);
  EXPECT_EQ(c.b.att[0], 1.0);   // no detach applied
  EXPECT_EQ(c.b.mode[0], 1.0);  // no switch applied
  ASSERT_EQ(c.rec.events.size(), 1u);
  EXPECT_EQ(c.rec.events[0].kind, EventKind::touch);
  // a frozen lane ignores later events
  c.apply(true, true, false);
  EXPECT_EQ(c.b.att[0], 1.0);
  EXPECT_EQ(c.rec.events.size(), 1u);
}

}  // namespace
}  // namespace podia
