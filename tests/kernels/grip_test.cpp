// Attachment that can fail (kernels/events.hpp D and Fr, kernels/control.hpp): a foot whose
// tension passes the adhesion limit, or whose load leaves the friction cone, lets go at the
// located time; the landing check; and the limits off (the keys' 0) change nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "kernels/stepper.hpp"
#include "support.hpp"

namespace podia {
namespace {

/// A point mass of weight mg on one foot, gamma = 10, c_x = c_y = 1.
test::ScalarRun one_foot(double mg) {
  test::ScalarRun r;
  Model& m = r.model;
  m.feet = 1;
  m.spacing = 0;
  m.body_length = 0;
  m.mg = mg;
  m.gamma = 10;
  m.cx = m.cy = 1;
  return r;
}

/// A point mass hanging from one foot planted above it, only the passive spring acting
/// (F_max = 0): G = (0, 3), the body at rest at (0, 1.5) (l = l_o, no load), mg = 0.4,
/// gamma = 10 (mu = 0.04), c_y = k_p = 1. With u = l - l_o the stretch,
///   mu u'' + c_y u' + k_p u = mg,  u(0) = u'(0) = 0,
///   u(t) = (mg / k_p) (1 - (r2 e^{r1 t} - r1 e^{r2 t}) / (r2 - r1)),  mu r^2 + c_y r + k_p = 0,
/// and the foot's tension is k_p u (it rises to mg = 0.4 < k_p (l_max - l_o) = 0.5: no detach).
test::ScalarRun hanging(double adhesion) {
  test::ScalarRun r = one_foot(0.4);
  Model& m = r.model;
  m.adhesion = adhesion;
  r.state.body = {0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0};
  r.state.gx = {0.0};
  r.state.gy = {3.0};
  r.state.mode = {-1.0};
  r.state.att = {1.0};
  r.state.ready = {0.0};
  r.state.fmax = {0.0};
  return r;
}

double hanging_tension(double t) {
  const double mu = 0.04, mg = 0.4;
  const double disc = std::sqrt(1 - 4 * mu);
  const double r1 = (-1 + disc) / (2 * mu), r2 = (-1 - disc) / (2 * mu);
  return mg * (1 - (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1));
}

/// When the hanging foot's tension first reaches `limit` (bisection on the closed form; it rises).
double hanging_time(double limit) {
  double a = 0, b = 20;
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (a + b);
    (hanging_tension(c) < limit ? a : b) = c;
  }
  return 0.5 * (a + b);
}

TEST(Grip, AFootWhoseTensionPassesTheAdhesionLimitLetsGoAtTheLocatedTime) {
  for (const double limit : {0.1, 0.25, 0.35}) {
    test::ScalarRun r = hanging(limit);
    r.run(0.01, 400);
    ASSERT_FALSE(r.rec.events.empty()) << limit;
    const test::Event& e = r.rec.events.front();
    EXPECT_EQ(e.kind, EventKind::adhesion) << limit;
    EXPECT_EQ(e.foot, 0);
    const double want = hanging_time(limit);
    std::printf("adhesion %.2f: let go at t = %.8f, closed form %.8f\n", limit, e.t, want);
    EXPECT_NEAR(e.t, want, 2e-5) << limit;  // the secant root of a smooth function in a step of 0.01
    for (const test::Event& x : r.rec.events) EXPECT_NE(x.kind, EventKind::detach);
    // it let go, and planted again where its swing ray meets the ground below: at once (tau = 0)
    // where that landing holds, later where it would not (A = 0.1: the ray's landing at
    // l = y / cos(pi/6) > l_o would be stretched past the limit until the body falls further)
    ASSERT_GE(r.rec.events.size(), 2u);
    EXPECT_EQ(r.rec.events[1].kind, EventKind::attach);
    if (limit > 0.2)
      EXPECT_EQ(r.rec.events[1].t, e.t);
    else
      EXPECT_GT(r.rec.events[1].t, e.t + 0.01);
    EXPECT_NE(r.state.gy[0], 3.0);
  }
  // the hanging foot's tension never reaches 0.45: it holds, and nothing else happens
  test::ScalarRun r = hanging(0.45);
  r.run(0.01, 400);
  for (const test::Event& x : r.rec.events) EXPECT_NE(x.kind, EventKind::adhesion);
  EXPECT_EQ(r.state.att[0], 1.0);
}

TEST(Grip, NoLimitIsTheDefaultBitForBit) {
  // the keys' 0 means no limit; a limit that is never reached changes no bit either
  test::ScalarRun off = hanging(0.0), never = hanging(1e6);
  off.run(0.01, 300);
  never.run(0.01, 300);
  EXPECT_EQ(std::memcmp(&off.state.body, &never.state.body, sizeof off.state.body), 0);
  EXPECT_EQ(off.rec.events.size(), never.rec.events.size());
  EXPECT_FALSE(test::params_of(off.model).grip);
  EXPECT_TRUE(test::params_of(never.model).grip);
}

/// A point mass on one pushing foot leaning back at angle phi from the normal (G behind it),
/// the body sliding forward at speed v: the foot leans further, and with mu below tan(phi) the
/// compressed foot's load leaves the friction cone.
test::ScalarRun leaning(double mu, double phi, double v) {
  test::ScalarRun r = one_foot(1.0);
  Model& m = r.model;
  m.kp = 1;
  m.friction = mu;
  const double l = 1.2;  // < l_o: the passive spring pushes (compression)
  r.state.body = {0.0, l * std::cos(phi), 0.0, v, 0.0, 0.0, 0.0};
  r.state.gx = {-l * std::sin(phi)};
  r.state.gy = {0.0};
  r.state.mode = {1.0};
  r.state.att = {1.0};
  r.state.ready = {0.0};
  r.state.fmax = {0.0};
  return r;
}

TEST(Grip, ACompressedFootLetsGoWhereItsLoadLeavesTheFrictionCone) {
  const double cone = 0.3, mu = std::tan(cone);  // the cone's half angle: 0.3 rad
  test::ScalarRun r = leaning(mu, 0.2, 2.0);
  r.run(0.01, 100);
  ASSERT_FALSE(r.rec.events.empty());
  const test::Event& e = r.rec.events.front();
  ASSERT_EQ(e.kind, EventKind::friction);
  // Until it lets go the run is the frictionless one (no event, no extra sub-step), so that run
  // taken to e.t shows the foot's angle there: the cone's, to the secant root's error.
  test::ScalarRun ref = leaning(0.0, 0.2, 2.0);
  const double dt = 0.01;
  const std::int64_t k = std::int64_t(std::floor(e.t / dt));
  ref.run(dt, k);
  ref.run(e.t - double(k) * dt, 1);
  ASSERT_NEAR(ref.state.t, e.t, 1e-15);
  const double vx = ref.state.body.x - ref.state.gx[0], vy = ref.state.body.y - ref.state.gy[0];
  const double l = std::hypot(vx, vy);
  const double F = -(l - 1.5);  // the passive spring alone (F_max = 0): compression > 0
  std::printf("friction mu = tan 0.3: let go at t = %.8f, angle there %.8f\n", e.t, std::atan2(vx, vy));
  EXPECT_GT(F, 0.0);
  EXPECT_NEAR(std::atan2(std::abs(vx), vy), cone, 1e-4);  // the secant root: O(dt^2) in a fast lean
  EXPECT_GT(e.t, 0.0);
  // a coefficient above tan of every angle it reaches holds
  test::ScalarRun hold = leaning(10.0, 0.2, 2.0);
  hold.run(0.01, 20);
  for (const test::Event& x : hold.rec.events) EXPECT_NE(x.kind, EventKind::friction);
}

TEST(Grip, AFootInTensionIsHeldByAdhesionAloneNotFriction) {
  // the hanging foot is in tension: a tiny friction coefficient does not make it let go
  test::ScalarRun r = hanging(0.0);
  r.model.friction = 1e-6;
  r.run(0.01, 300);
  for (const test::Event& x : r.rec.events) EXPECT_NE(x.kind, EventKind::friction);
  EXPECT_EQ(r.state.att[0], 1.0);
}

TEST(Grip, ALandingThatWouldNotHoldIsNotPlanted) {
  // a fresh foot pulls at l = s: its tension is F_max (1 - b) Phi(l_max - s) + k_p (s - l_o)
  Model m;
  m.adhesion = 0.3;
  const LaneParams<double> p = test::params_of(m);
  // at s = l_max only the spring pulls: tension 0.5 > 0.3, it would let go at once
  EXPECT_NEAR(landing_hold(p, 1.0, 2.0), 0.3 - 0.5, 1e-15);
  // at s = l_o with Phi(0.5) = 0.5 / 0.9 of F_max = 0.4: tension 0.2222..., margin 0.0777...
  EXPECT_NEAR(landing_hold(p, 0.4, 1.5), 0.3 - 0.4 * 0.5 / 0.9, 1e-15);
  EXPECT_EQ(landing_hold(p, 1.0, std::numeric_limits<double>::infinity()), -1.0);
  // try_attach refuses the first and plants the second
  BatchStorage<double> b(1);
  b.lanes.body = {0.0, 2.0 * std::cos(m.dtheta), 0.0, 0.0, 0.0, 0.0, 0.0};
  b.lanes.alive = 1;
  b.att[0] = 0;
  b.mode[0] = 1;
  b.fmax[0] = 1.0;
  test::Recorder rec;
  const Feet<double> f = b.view();
  const FootGeometry<double> g = foot_geometry(0.0, b.lanes.body.y, 1.0, 0.0, 0.0, 0.0, 0.0);
  try_attach(p, 0, f, FlatTerrain{}, g, true, 0.0, rec);
  EXPECT_EQ(b.att[0], 0.0);  // ray length 2 = l_max: tension 0.5 would pass the limit
  Model loose = m;
  loose.adhesion = 0.6;
  try_attach(test::params_of(loose), 0, f, FlatTerrain{}, g, true, 0.0, rec);
  EXPECT_EQ(b.att[0], 1.0);
}

}  // namespace
}  // namespace podia
