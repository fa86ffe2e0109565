// kernels/body.hpp: the equations of motion. A single vertical foot settles to the root of the
// vertical equation worked out by hand; body_rates of a hand-built two-foot state; RK4 on the
// linear free fall; ETDRK4 exact on the damped fall at any lambda h, equal to RK4 without
// damping, and fourth order.
#include "kernels/body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support.hpp"

namespace podia {
namespace {

/// One vertical foot under a point mass on flat ground, at rest at y0 = 1 (so G = (0, 0)).
test::ScalarRun vertical_foot(double fmax, double mg, double gamma) {
  test::ScalarRun r;
  r.model.feet = 1;
  r.model.spacing = 0;
  r.model.body_length = 0;
  r.model.mg = mg;
  r.model.gamma = gamma;
  const std::vector<double> theta0{0.0}, fm{fmax};
  r.state = initial_instance(r.model, r.terrain, 1.0, 0.0, theta0, fm);
  return r;
}

TEST(Body, VerticalFootStartsPlantedBelowTheBody) {
  test::ScalarRun r = vertical_foot(0.45, 0.3, 1.0);
  EXPECT_EQ(r.state.gx[0], 0.0);
  EXPECT_EQ(r.state.gy[0], 0.0);
  EXPECT_EQ(r.state.att[0], 1.0);
  EXPECT_EQ(r.state.mode[0], 1.0);  // sin theta = 0 is not "ahead": push
}

TEST(Body, VerticalFootSettlesOnTheRisingRamp) {
  // Vertical equation at rest, l = y, push: F_max Phi(y - l_min) - k_p (y - l_o) = mg.
  // F_max = 0.45, mg = 0.3 on the rising ramp s = y - 1 in [0, 0.9):
  //   0.45 s / 0.9 - (s - 0.5) = 0.3  ->  0.5 - 0.5 s = 0.3  ->  s = 0.4,  y* = 1.4.
  // (It is the only root: for s < 0 the left side is 0.5 - s > 0.3, and on the falling ramp it
  // is below 0.05.) The slope F_max / 0.9 - k_p = -0.5 < 0 makes it stable; with gamma = 1
  // (mu = 0.3, c_y = 1) the slowest mode decays like exp(-0.61 t), so t = 40 leaves < 1e-9.
  // (The example F_max = 1, mg = 0.3 has no rising-ramp root: (y-1)/0.9 - (y-1.5) = 0.3
  // gives y = -0.8, and a rising-ramp root with F_max / 0.9 > k_p would be unstable anyway;
  // its root is on the falling ramp, the next test.)
  test::ScalarRun r = vertical_foot(0.45, 0.3, 1.0);
  r.run(0.01, 4000);
  EXPECT_NEAR(r.state.body.y, 1.4, 1e-6);
  EXPECT_NEAR(r.state.body.vy, 0.0, 1e-6);
  EXPECT_EQ(r.state.body.x, 0.0);  // no x force from a vertical foot, exactly
  EXPECT_EQ(r.state.att[0], 1.0);
  EXPECT_EQ(r.state.alive, 1.0);
  EXPECT_TRUE(r.rec.events.empty());  // nothing switches or detaches
}

TEST(Body, VerticalFootSettlesOnTheFallingRamp) {
  // F_max = 1, mg = 0.3: on the falling ramp s in [0.9, 1): 10 (1 - s) - (s - 0.5) = 0.3
  //   -> 10.2 = 11 s -> s = 10.2 / 11,  y* = 1 + 10.2 / 11 = 1.92727...   (stable: slope -11).
  // The rising ramp 0.5 + s / 9 stays above 0.3, so the body climbs there from y = 1.
  test::ScalarRun r = vertical_foot(1.0, 0.3, 1.0);
  r.run(0.01, 4000);
  EXPECT_NEAR(r.state.body.y, 1.0 + 10.2 / 11.0, 1e-6);
  EXPECT_NEAR(r.state.body.vy, 0.0, 1e-6);
  EXPECT_EQ(r.state.att[0], 1.0);  // it never passed l_max
  EXPECT_TRUE(r.rec.events.empty());
}

/// A hand-built two-foot state (feet at d_n = -0.5, +0.5, beta = 0), chosen with 3-4-5 triangles:
///   body (0, 1.5), velocity (0.2, -0.1), beta' = 0.3;  mg = 1, gamma = 10 (mu = 0.1),
///   c = (1, 1, 10), D = 2 (I = 0.04 * 0.1 * 4 = 0.016).
///   foot 0: P = (-0.5, 1.5), G = (0.4, 0.3): v = (-0.9, 1.2), l = 1.5, pulling, F_max = 0.9
///           F_a = -0.9 Phi(2 - 1.5) = -0.9 * 0.5 / 0.9 = -0.5; spring 0; F = -0.5
///           force on body F v / l = -0.5 (-0.6, 0.8) = (0.3, -0.4); torque -0.5 * -0.4 = 0.2
///   foot 1: P = (0.5, 1.5), G = (-0.46, 0.22): v = (0.96, 1.28), l = 1.6, pushing, F_max = 1.5
///           F_a = 1.5 Phi(0.6) = 1.5 * 2/3 = 1; spring -(1.6 - 1.5) = -0.1; F = 0.9
///           force 0.9 (0.6, 0.8) = (0.54, 0.72); torque 0.5 * 0.72 = 0.36
struct TwoFeet {
  Model m;
  BatchStorage<double> b{2};
  Body<double> s{0.0, 1.5, 0.0, 0.2, -0.1, 0.3, 0.0};
  TwoFeet() {
    m.feet = 2;
    m.spacing = 1.0;
    m.body_length = 2.0;
    m.mg = 1.0;
    m.gamma = 10.0;
    b.gx = {0.4, -0.46};
    b.gy = {0.3, 0.22};
    b.mode = {-1.0, 1.0};
    b.att = {1.0, 1.0};
    b.fmax = {0.9, 1.5};
  }
};

TEST(Body, RatesOfAHandBuiltTwoFootState) {
  TwoFeet c;
  const Body<double> r = body_rates(test::params_of(c.m), 2, test::feet_of(test::params_of(c.m), c.b), c.s);
  EXPECT_EQ(r.x, 0.2);
  EXPECT_EQ(r.y, -0.1);
  EXPECT_EQ(r.beta, 0.3);
  // x'' = (0.3 + 0.54 - 1 * 0.2) / 0.1 = 6.4
  EXPECT_NEAR(r.vx, 6.4, 1e-12);
  // y'' = (-0.4 + 0.72 - 1 * (-0.1) - 1) / 0.1 = -5.8
  EXPECT_NEAR(r.vy, -5.8, 1e-12);
  // beta'' = (0.2 + 0.36 - 10 * 0.3) / 0.016 = -152.5  (torque = cross product of offset and force)
  EXPECT_NEAR(r.w, -152.5, 1e-10);
  // W' = sum F_a dl/dt, dP = (vx - d sin(beta) beta', vy + d cos(beta) beta'):
  //   foot 0: dP = (0.2, -0.25), dl = (-0.9 * 0.2 + 1.2 * -0.25) / 1.5 = -0.32, F_a dl = 0.16
  //   foot 1: dP = (0.2, 0.05),  dl = (0.96 * 0.2 + 1.28 * 0.05) / 1.6 = 0.16, F_a dl = 0.16
  EXPECT_NEAR(r.W, 0.32, 1e-12);
}

TEST(Body, DetachedFootExertsNoForce) {
  TwoFeet c;
  c.b.att[1] = 0.0;  // foot 1 in recovery: only foot 0 remains
  const Body<double> r = body_rates(test::params_of(c.m), 2, test::feet_of(test::params_of(c.m), c.b), c.s);
  EXPECT_NEAR(r.vx, (0.3 - 0.2) / 0.1, 1e-12);
  EXPECT_NEAR(r.vy, (-0.4 + 0.1 - 1.0) / 0.1, 1e-12);
  EXPECT_NEAR(r.w, (0.2 - 3.0) / 0.016, 1e-10);
  EXPECT_NEAR(r.W, 0.16, 1e-12);
  c.b.att[0] = 0.0;  // both detached: damping and weight only
  const Body<double> q = body_rates(test::params_of(c.m), 2, test::feet_of(test::params_of(c.m), c.b), c.s);
  EXPECT_NEAR(q.vx, -0.2 / 0.1, 1e-12);
  EXPECT_NEAR(q.vy, (0.1 - 1.0) / 0.1, 1e-12);
  EXPECT_NEAR(q.w, -3.0 / 0.016, 1e-10);
  EXPECT_EQ(q.W, 0.0);
}

TEST(Body, PointMassKeepsItsTiltFrozen) {
  TwoFeet c;
  c.m.spacing = 0.0;  // I = 0 -> inv_I = 0
  const Body<double> r = body_rates(test::params_of(c.m), 2, test::feet_of(test::params_of(c.m), c.b), c.s);
  EXPECT_EQ(r.w, 0.0);
}

TEST(Body, Rk4MatchesTheLinearFreeFall) {
  // All feet detached: mu vy' = -c_y vy - mg, from rest: vy(t) = -(mg/c_y)(1 - exp(-t c_y/mu)),
  // y(t) = y0 - (mg/c_y) t + (mg/c_y)(mu/c_y)(1 - exp(-t c_y/mu)); mu = 0.1, mg = 1, c_y = 1.
  // RK4's local error is (h/tau)^5 / 120 ~ 8e-8 for h = 0.01, tau = 0.1.
  TwoFeet c;
  c.b.att = {0.0, 0.0};
  const LaneParams<double> p = test::params_of(c.m);
  Body<double> s{0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double h = 0.01;
  for (int i = 0; i < 50; ++i) s = rk4(p, 2, test::feet_of(p, c.b), s, h);
  const double t = 0.5, tau = 0.1;
  EXPECT_NEAR(s.vy, -(1 - std::exp(-t / tau)), 1e-6);
  EXPECT_NEAR(s.y, 1.0 - t + tau * (1 - std::exp(-t / tau)), 1e-7);
  EXPECT_EQ(s.x, 0.0);
}

TEST(Body, Rk4HandsOnTheTiltOfItsResultAndTakesKnownRatesAsTheyAre) {
  // rk4 takes each stage's sincos a stage early, from the tilt rate w of the stage before:
  // the tilt it hands on must be cos_sin of the tilt it returns, bit for bit, whether the
  // first stage is computed or given; and the given rates must be what it uses.
  TwoFeet c;
  c.s.beta = 0.21;
  const LaneParams<double> p = test::params_of(c.m);
  const double h = 0.03;
  CosSin<double> tilt{};
  Body<double> k1{};
  const Body<double> a = rk4(p, 2, test::feet_of(p, c.b), c.s, h, &k1, false, &tilt);
  EXPECT_NE(a.beta, c.s.beta);
  const CosSin<double> want = cos_sin(a.beta);
  EXPECT_EQ(tilt.cos, want.cos);
  EXPECT_EQ(tilt.sin, want.sin);
  EXPECT_EQ(k1.beta, c.s.w);  // a state's tilt rate is its own w
  CosSin<double> tilt_known{};
  Body<double> given = k1;
  const Body<double> b = rk4(p, 2, test::feet_of(p, c.b), c.s, h, &given, true, &tilt_known);
  EXPECT_EQ(b.x, a.x);
  EXPECT_EQ(b.beta, a.beta);
  EXPECT_EQ(b.w, a.w);
  EXPECT_EQ(tilt_known.sin, want.sin);
  // other first-stage rates change the result (they are used, not recomputed)
  given = k1;
  given.w += 0.5;
  given.beta += 0.5;
  const Body<double> d = rk4(p, 2, test::feet_of(p, c.b), c.s, h, &given, true, &tilt_known);
  EXPECT_NE(d.w, a.w);
  EXPECT_NE(d.beta, a.beta);
  EXPECT_EQ(tilt_known.sin, cos_sin(d.beta).sin);
}

TEST(Body, LevelSubstrateHasTheLevelGravityToTheBit) {
  Model m;
  m.mg = 0.1 + 0.2;  // not a round number
  const LaneParams<double> p = test::params_of(m);
  EXPECT_EQ(p.mg_x, 0.0);
  EXPECT_EQ(p.mg_y, m.mg);
  m.incline = 90.0;  // a wall: all of the weight along it, exactly
  EXPECT_EQ(test::params_of(m).mg_x, m.mg);
  EXPECT_EQ(test::params_of(m).mg_y, 0.0);
  m.incline = -90.0;
  EXPECT_EQ(test::params_of(m).mg_x, -m.mg);
  m.incline = 30.0;
  EXPECT_NEAR(test::params_of(m).mg_x, 0.5 * m.mg, 1e-15);
  EXPECT_NEAR(test::params_of(m).mg_y, std::sqrt(3.0) / 2 * m.mg, 1e-15);
}

TEST(Body, AFootAlongTheVerticalHoldsTheBodyStillOnASlope) {
  // Substrate at alpha = 30 deg; one spring foot (F_max = 0) under a point mass, along the
  // true vertical: v = l (sin alpha, cos alpha) in the substrate's frame. At rest the foot
  // force F = -k_p (l - l_o) balances the weight when F = mg, i.e. l = l_o - mg / k_p = 1.2;
  // then F v.x / l = mg sin alpha (along the slope) and F v.y / l = mg cos alpha (normal).
  Model m;
  m.feet = 1;
  m.spacing = 0.0;
  m.body_length = 0.0;
  m.mg = 0.3;
  m.incline = 30.0;
  BatchStorage<double> b(1);
  const double l = 1.2, sa = 0.5, ca = std::sqrt(3.0) / 2;
  b.gx = {-l * sa};
  b.gy = {1.0 - l * ca};
  b.mode = {1.0};
  b.att = {1.0};
  b.fmax = {0.0};
  const LaneParams<double> p = test::params_of(m);
  const Body<double> s{0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Body<double> r = body_rates(p, 1, test::feet_of(p, b), s);
  EXPECT_NEAR(r.vx, 0.0, 1e-13);
  EXPECT_NEAR(r.vy, 0.0, 1e-13);
  // the same foot on level ground leaves the along-slope part unbalanced: x'' = mg sin alpha / mu
  m.incline = 0.0;
  const LaneParams<double> q = test::params_of(m);
  const Body<double> r0 = body_rates(q, 1, test::feet_of(q, b), s);
  EXPECT_NEAR(r0.vx, m.mg * sa / m.mu(), 1e-12);
  EXPECT_NEAR(r0.vy, m.mg * (ca - 1.0) / m.mu(), 1e-12);
}

// ---- ETDRK4 ---------------------------------------------------------------------------

/// n ETDRK4 steps of h from s.
Body<double> etd_steps(const LaneParams<double>& p, int feet, const Feet<double>& f, Body<double> s, double h,
                       int n) {
  const EtdCoeffs<double> c = etd_coeffs(p, h);
  for (int i = 0; i < n; ++i) s = etd4(p, feet, f, s, h, c);
  return s;
}

TEST(Body, Etd4IsExactForTheDampedFallWhereRk4BlowsUp) {
  // All feet detached: the force is constant (gravity), mu = 0.1, lambda = c / mu. With
  // lambda = 10 (x, y) and 100 (tilt: c_b = 10 I), from vx = 1, vy = 0, w = 0.3:
  //   vy -> -g / lambda_y = -1: vy(t) = -(1 - e^{-10 t}), y(t) = 1 - t + 0.1 (1 - e^{-10 t}),
  //   vx(t) = e^{-10 t}, x(t) = 0.1 (1 - e^{-10 t}), w(t) = 0.3 e^{-100 t}, beta = 0.003 (1 - e^{-100 t}).
  // At lambda h = 5 and 50 (h = 0.5, 5 for x, y) ETDRK4 is exact to rounding; RK4's factor
  // R(-5) = 13.7 per step makes it blow up.
  for (double h : {0.5, 5.0}) {
    TwoFeet c;
    c.b.att = {0.0, 0.0};
    c.m.cx = c.m.cy = 1.0;
    c.m.cb = 100.0 * c.m.inertia();
    const LaneParams<double> p = test::params_of(c.m);
    const Feet<double> f = test::feet_of(p, c.b);
    const Body<double> s0{0.0, 1.0, 0.0, 1.0, 0.0, 0.3, 0.0};
    const int n = 4;
    const Body<double> e = etd_steps(p, 2, f, s0, h, n);
    const double t = n * h, ex = std::exp(-10 * t), eb = std::exp(-100 * t);
    EXPECT_NEAR(e.vy, -(1 - ex), 1e-14) << h;
    EXPECT_NEAR(e.y, 1 - t + 0.1 * (1 - ex), 1e-14 * (1 + t)) << h;
    EXPECT_NEAR(e.vx, ex, 1e-14) << h;
    EXPECT_NEAR(e.x, 0.1 * (1 - ex), 1e-15) << h;
    EXPECT_NEAR(e.w, 0.3 * eb, 1e-15) << h;
    EXPECT_NEAR(e.beta, 0.003 * (1 - eb), 1e-15) << h;
    Body<double> r = s0;
    for (int i = 0; i < n; ++i) r = rk4(p, 2, f, r, h);
    EXPECT_FALSE(std::abs(r.vy) < 10.0) << h;  // RK4 is unstable there (huge or NaN)
  }
}

TEST(Body, Etd4EqualsRk4WithoutDamping) {
  // c = 0: A = [[0, 1], [0, 0]] and the feet detached (a constant force): both are exact on the
  // quadratic fall and agree to rounding (100 steps: a few ulps of |v| ~ 10 apart).
  TwoFeet c;
  c.b.att = {0.0, 0.0};
  c.m.cx = c.m.cy = c.m.cb = 0.0;
  const LaneParams<double> p = test::params_of(c.m);
  const Feet<double> f = test::feet_of(p, c.b);
  Body<double> s{0.3, 1.0, 0.1, 0.5, 0.2, -0.4, 0.0}, r = s;
  const double h = 0.01;
  s = etd_steps(p, 2, f, s, h, 100);
  for (int i = 0; i < 100; ++i) r = rk4(p, 2, f, r, h);
  EXPECT_NEAR(s.x, r.x, 1e-15 * (1 + 10 * std::abs(r.x)));
  EXPECT_NEAR(s.y, r.y, 1e-15 * (1 + 10 * std::abs(r.y)));
  EXPECT_NEAR(s.beta, r.beta, 1e-15 * (1 + 10 * std::abs(r.beta)));
  EXPECT_NEAR(s.vx, r.vx, 1e-15 * (1 + 10 * std::abs(r.vx)));
  EXPECT_NEAR(s.vy, r.vy, 1e-15 * (1 + 10 * std::abs(r.vy)));
  EXPECT_NEAR(s.w, r.w, 1e-15 * (1 + 10 * std::abs(r.w)));
  EXPECT_NEAR(s.y, 1.0 + 0.2 - 0.5 * 10.0, 1e-13);  // y0 + vy t - g t^2 / 2, g = mg / mu = 10, t = 1
}

TEST(Body, Etd4IsFourthOrderWithAttachedFeet) {
  // The hand-built two-foot state, feet attached, one step of h against 64 steps of h / 64:
  // the local error falls as h^5 (halving h gains ~32x), with and without damping.
  for (double cdamp : {0.0, 1.0}) {
    TwoFeet c;
    c.m.cx = c.m.cy = cdamp;
    c.m.cb = cdamp * 10.0 * c.m.inertia();  // lambda_b = 10
    const LaneParams<double> p = test::params_of(c.m);
    const Feet<double> f = test::feet_of(p, c.b);
    double last = 0;
    for (double h : {0.02, 0.01, 0.005}) {
      const Body<double> a = etd_steps(p, 2, f, c.s, h, 1), b = etd_steps(p, 2, f, c.s, h / 64, 64);
      const double err =
          std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.vx - b.vx) + std::abs(a.vy - b.vy);
      if (last > 0) {
        EXPECT_GT(last / err, 20.0) << cdamp << " " << h;
        EXPECT_LT(last / err, 45.0) << cdamp << " " << h;
      }
      last = err;
    }
  }
}

TEST(Body, Etd4KeepsThePointMassTiltFrozenAndTakesKnownRatesAsTheyAre) {
  TwoFeet c;
  c.s.beta = 0.21;
  {
    TwoFeet pm = c;
    pm.m.spacing = 0.0;  // I = 0 -> inv_I = 0
    pm.s.w = 0.0;
    const LaneParams<double> p = test::params_of(pm.m);
    const Body<double> r = etd_steps(p, 2, test::feet_of(p, pm.b), pm.s, 0.05, 10);
    EXPECT_EQ(r.beta, 0.21);
    EXPECT_EQ(r.w, 0.0);
  }
  const LaneParams<double> p = test::params_of(c.m);
  const Feet<double> f = test::feet_of(p, c.b);
  const double h = 0.03;
  const EtdCoeffs<double> k = etd_coeffs(p, h);
  CosSin<double> tilt{};
  Body<double> k1{};
  const Body<double> a = etd4(p, 2, f, c.s, h, k, &k1, false, &tilt);
  EXPECT_EQ(tilt.sin, cos_sin(a.beta).sin);
  const Body<double> want = body_rates(p, 2, f, c.s);
  EXPECT_EQ(k1.vx, want.vx);
  EXPECT_EQ(k1.w, want.w);
  Body<double> given = k1;
  const Body<double> b = etd4(p, 2, f, c.s, h, k, &given, true);
  EXPECT_EQ(b.x, a.x);
  EXPECT_EQ(b.vy, a.vy);
  EXPECT_EQ(b.beta, a.beta);
  given.vy += 0.5;
  const Body<double> d = etd4(p, 2, f, c.s, h, k, &given, true);
  EXPECT_NE(d.vy, a.vy);
}

}  // namespace
}  // namespace podia
