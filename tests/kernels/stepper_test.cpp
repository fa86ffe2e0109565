// kernels/stepper.hpp: a whole step with its events, on cases with answers known by hand:
// free fall until the swing rays land, the recovery duration tau, a touch that fails the run,
// the non-finite and tilt clauses, idle lanes and the exact clock.
#include "kernels/stepper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

#include "support.hpp"

namespace podia {
namespace {

const double pi = std::numbers::pi;

/// The two-foot walker's model (presets: walker2): point mass, F_max = 2, mg = 1, gamma = 10.
Model walker_model() {
  Model m;
  m.feet = 2;
  m.spacing = 0;
  m.body_length = 0;
  m.mg = 1;
  m.gamma = 10;
  m.cx = m.cy = 1;
  return m;
}

test::ScalarRun walker(double y0, double fmax, double tau = 0.0) {
  test::ScalarRun r;
  r.model = walker_model();
  r.model.tau = tau;
  const std::vector<double> theta0{pi / 6, -pi / 6}, fm{fmax, fmax};
  r.state = initial_instance(r.model, r.terrain, y0, 0.0, theta0, fm);
  return r;
}

/// Free fall with linear damping from rest at y0 (mu = 0.1, mg = c_y = 1, tau_d = mu / c_y = 0.1):
///   y(t) = y0 - t + 0.1 (1 - exp(-10 t)).
double fall_y(double y0, double t) { return y0 - t + 0.1 * (1 - std::exp(-10 * t)); }
/// The time free fall from y0 reaches height h (Newton; y' = -(1 - exp(-10 t)) < 0).
double fall_time(double y0, double h) {
  double t = y0 - h + 0.1;
  for (int i = 0; i < 50; ++i) t -= (fall_y(y0, t) - h) / (-(1 - std::exp(-10 * t)));
  return t;
}

TEST(Stepper, FeetStartDetachedAndLandWhenTheRayReachesTheGround) {
  // From y0 = 3 the rays along +-pi/6 are 3 / cos(pi/6) = 3.46 > l_max: both feet start in
  // recovery; the body falls freely (no foot force) until the swing ray from P = (0, y) is
  // l_max long: y = l_max cos(pi/6) = sqrt(3). Both feet then plant at G = (l_max sin(pi/6), 0) = (1, 0).
  test::ScalarRun r = walker(3.0, 2.0);
  ASSERT_EQ(r.state.att[0], 0.0);
  ASSERT_EQ(r.state.att[1], 0.0);
  const double t_land = fall_time(3.0, std::sqrt(3.0));  // about 1.368
  double max_err = 0;
  r.run(0.01, 130, [&](const Instance& s) {  // to t = 1.30, still falling
    max_err = std::max(max_err, std::abs(s.body.y - fall_y(3.0, s.t)));
    EXPECT_EQ(s.body.x, 0.0);
  });
  EXPECT_LT(max_err, 1e-7);  // detached feet exert no force: the fall is the analytic one
  EXPECT_TRUE(r.rec.events.empty());
  r.run(0.01, 20);  // to t = 1.5
  ASSERT_GE(r.rec.events.size(), 2u);
  for (int n = 0; n < 2; ++n) {
    EXPECT_EQ(r.rec.events[n].kind, EventKind::attach);
    EXPECT_NEAR(r.rec.events[n].t, t_land, 1e-7);
  }
  EXPECT_EQ(r.state.att[0], 1.0);
  EXPECT_EQ(r.state.att[1], 1.0);
  EXPECT_NEAR(r.state.gx[0], 1.0, 1e-6);
  EXPECT_NEAR(r.state.gy[0], 0.0, 1e-6);
}

TEST(Stepper, RecoveryLastsTau) {
  // Walker with tau = 0.5: each foot that detaches at t_d reattaches no earlier than t_d + tau,
  // and at t_d + tau (located, to rounding) when its swing ray lands then; while detached it
  // stays detached in every step.
  const double tau = 0.5;
  test::ScalarRun r = walker(1.0, 2.0, tau);
  std::vector<std::vector<double>> att(2);
  std::vector<double> times;
  // (to t = 20: with tau = 0.5 the walker loses height and touches at t ~ 22.7)
  r.run(0.01, 2000, [&](const Instance& s) {
    times.push_back(s.t);
    for (int n = 0; n < 2; ++n) att[n].push_back(s.att[n]);
  });
  std::map<int, double> detached_at;
  int strokes = 0;
  for (const test::Event& e : r.rec.events) {
    if (e.kind == EventKind::detach) detached_at[e.foot] = e.t;
    if (e.kind == EventKind::attach && detached_at.count(e.foot)) {
      const double td = detached_at[e.foot];
      EXPECT_GE(e.t, td + tau - 1e-9) << "foot " << e.foot << " detached at " << td;
      EXPECT_NEAR(e.t, td + tau, 1e-9) << "foot " << e.foot << " detached at " << td;
      for (std::size_t i = 0; i < times.size(); ++i) {
        if (times[i] > td + 1e-9 && times[i] < td + tau - 1e-9) {
          EXPECT_EQ(att[e.foot][i], 0.0) << times[i];
        }
      }
      detached_at.erase(e.foot);
      ++strokes;
    }
  }
  EXPECT_GE(strokes, 4);
  EXPECT_EQ(r.state.fail, 0.0);
}

TEST(Stepper, TouchFailsTheRunWhenTheBodyReachesTheGround) {
  // k_p = 0 and F_max = 0: the planted feet exert no force at all, so the body falls freely
  // from y0 = 0.5 and touches y = 0 at the root of 0.5 - t + 0.1 (1 - exp(-10 t)) (t ~ 0.6).
  test::ScalarRun r = walker(0.5, 0.0);
  r.model.kp = 0;
  r.run(0.01, 200);
  EXPECT_EQ(r.state.fail, double(fail_touch));
  EXPECT_EQ(r.state.alive, 0.0);
  const double t_touch = fall_time(0.5, 0.0);
  EXPECT_NEAR(r.state.fail_time, t_touch, 1e-3);
  EXPECT_NEAR(r.state.fail_time, t_touch, 1e-6);  // located by the secant on a near-linear fall
  EXPECT_NEAR(r.state.body.y, 0.0, 1e-6);         // frozen where it touched
  ASSERT_FALSE(r.rec.events.empty());
  EXPECT_EQ(r.rec.events.back().kind, EventKind::touch);
}

TEST(Stepper, NonFiniteStateRestoresTheStepStartAndFreezes) {
  // A foot planted at its own body point has l = 0: its direction v / l is 0/0.
  test::ScalarRun r = walker(1.0, 2.0);
  r.state.gx[0] = 0.0;
  r.state.gy[0] = 1.0;
  const Body<double> start = r.state.body;
  r.run(0.01, 5);
  EXPECT_EQ(r.state.fail, double(fail_nonfinite));
  EXPECT_EQ(r.state.alive, 0.0);
  EXPECT_EQ(r.state.fail_time, 0.01);
  EXPECT_EQ(r.state.body.y, start.y);
  EXPECT_EQ(r.state.body.x, start.x);
}

TEST(Stepper, TiltBeyondBetaMaxFails) {
  test::ScalarRun r;
  r.model.feet = 2;
  r.model.spacing = 1;
  r.model.body_length = 2;
  const std::vector<double> theta0{0.0, 0.0}, fm{1.0, 1.0};
  r.state = initial_instance(r.model, r.terrain, 1.0, 0.6, theta0, fm);  // beta0 = 0.6 > 0.5
  r.run(0.01, 3);
  EXPECT_EQ(r.state.fail, double(fail_tilt));
  EXPECT_EQ(r.state.fail_time, 0.01);
  EXPECT_EQ(r.state.alive, 0.0);
}

TEST(Stepper, ZeroLengthStepLeavesTheLaneAloneAndTheClockIsExact) {
  test::ScalarRun r = walker(1.0, 2.0);
  BatchStorage<double> b(2);
  pack(b, 0, r.state);
  const LaneParams<double> p = test::params_of(r.model);
  const EventScratch<double> ev = b.scratch();
  prime_events(p, 2, b.view(), FlatTerrain{}, b.lanes, ev);
  const Body<double> before = b.lanes.body;
  step(p, 2, b.view(), FlatTerrain{}, StepConfig{}, b.lanes, ev, 0.0, 0.01, r.rec);
  EXPECT_EQ(b.lanes.body.x, before.x);
  EXPECT_EQ(b.lanes.body.y, before.y);
  EXPECT_EQ(b.lanes.t, 0.0);
  // 1000 steps of 0.01 end at exactly t = 10 (t_next is given, not accumulated)
  for (int i = 0; i < 1000; ++i)
    step(p, 2, b.view(), FlatTerrain{}, StepConfig{}, b.lanes, ev, 0.01, (i + 1) * 0.01, r.rec);
  EXPECT_EQ(b.lanes.t, 10.0);
}

TEST(Stepper, FootAmplitudesFollowEveryEventBitForBit) {
  // foot_load reads amp = att (m F_max) and akp = att k_p, kept by whoever changes att, mode
  // or fmax. After every step, located or step-end, they must be those products exactly.
  for (const bool locate : {true, false}) {
    test::ScalarRun r = walker(1.0, 2.0, 0.5);  // strokes until t ~ 22.7 (test above)
    BatchStorage<double> b(2);
    pack(b, 0, r.state);
    const LaneParams<double> p = test::params_of(r.model);
    const EventScratch<double> ev = b.scratch();
    StepConfig cfg;
    cfg.locate = locate;
    prime_events(p, 2, b.view(), FlatTerrain{}, b.lanes, ev);
    int changes = 0;
    std::vector<double> att = b.att, mode = b.mode;
    for (int i = 0; i < 2000 && b.lanes.alive > 0.5; ++i) {
      step(p, 2, b.view(), FlatTerrain{}, cfg, b.lanes, ev, 0.01, (i + 1) * 0.01, r.rec);
      for (int n = 0; n < 2; ++n) {
        ASSERT_EQ(b.amp[n], b.att[n] * (b.mode[n] * b.fmax[n])) << "step " << i << " foot " << n;
        ASSERT_EQ(b.akp[n], b.att[n] * p.kp) << "step " << i << " foot " << n;
        changes += (b.att[n] != att[n]) + (b.mode[n] != mode[n]);
      }
      att = b.att;
      mode = b.mode;
    }
    EXPECT_GT(changes, 10) << "locate " << locate;  // the walker detaches, reattaches and switches
  }
}

// ---- kinks of Phi as located events ------------------------------------------------------

/// Records, at each kink event, the foot's length and mode at the located state.
struct KinkProbe {
  const LaneParams<double>* p = nullptr;
  BatchStorage<double>* b = nullptr;
  int feet = 0;
  struct Hit {
    double t, l, mode;
    int foot;
  };
  std::vector<Hit> hits;
  int others = 0;
  void on_event(bool m, int n, EventKind k, double t) {
    if (!m) return;
    if (k != EventKind::kink) {
      ++others;
      return;
    }
    const Body<double>& s = b->lanes.body;
    const double dn = foot_offset(n, feet, *p);
    const double px = s.x + dn * std::cos(s.beta), py = s.y + dn * std::sin(s.beta);
    hits.push_back(
        {t, std::hypot(px - b->gx[std::size_t(n)], py - b->gy[std::size_t(n)]), b->mode[std::size_t(n)], n});
  }
};

/// The walker (y0 = 1, feet at -+pi/6, F_max = 2) for `steps` of dt with kinks located and reported.
KinkProbe walker_kinks(double dt, int steps, bool kinks) {
  test::ScalarRun r = walker(1.0, 2.0);
  BatchStorage<double> b(2);
  pack(b, 0, r.state);
  const LaneParams<double> p = test::params_of(r.model);
  StepConfig cfg;
  cfg.kinks = kinks;
  cfg.report_kinks = true;
  KinkProbe probe{&p, &b, 2, {}, 0};
  const Feet<double> f = b.view();
  const EventScratch<double> ev = b.scratch();
  const FlatTerrain ter{};
  prime_events(p, 2, f, ter, b.lanes, ev);
  for (int i = 0; i < steps; ++i) step(p, 2, f, ter, cfg, b.lanes, ev, dt, double(i + 1) * dt, probe);
  EXPECT_EQ(b.lanes.alive, 1.0);
  return probe;
}

/// A point mass on one or two feet that exert no force (F_max = 0, k_p = 0), gliding forward from
/// (0, 1.5) at vx = v0 while it falls (mu = 0.1, c_x = c_y = 1, so both damp at rate 10):
///   x(t) = 0.1 v0 (1 - exp(-10 t)),  y(t) = fall_y(1.5, t).
/// Foot n is planted ahead at (gx_n, 0): it pulls (e sin theta > 0) until the body point passes
/// over it. Then e sin theta_n = -(x - gx_n) / l_n falls through 0, and the foot switches to push
/// where it reaches -eps (hysteresis), or 0 (step).
test::ScalarRun glider(double v0, const std::vector<double>& gx, double band) {
  test::ScalarRun r;
  r.model = walker_model();
  r.model.feet = int(gx.size());
  r.model.kp = 0;
  r.model.switch_band = band;
  std::vector<double> theta0;
  for (const double g : gx) theta0.push_back(std::atan(g / 1.5));  // the ray from (0, 1.5) lands at g
  r.state = initial_instance(r.model, r.terrain, 1.5, 0.0, theta0, std::vector<double>(gx.size(), 0.0));
  r.state.body.vx = v0;
  return r;
}

/// The time at which -(x(t) - gx) / l(t) reaches -eps, by bisection on the closed forms above.
double switch_time(double v0, double gx, double eps) {
  auto tilt = [&](double t) {
    const double x = 0.1 * v0 * (1 - std::exp(-10 * t)) - gx, y = fall_y(1.5, t);
    return x / std::hypot(x, y) - eps;  // rises through 0 at the switch
  };
  double a = 0, b = 0.4;
  for (int i = 0; i < 200; ++i) (tilt(0.5 * (a + b)) > 0 ? b : a) = 0.5 * (a + b);
  return 0.5 * (a + b);
}

TEST(Stepper, HysteresisSwitchesWhereTheTiltIsTheBandPastZero) {
  // the located time's error is the dense output's, O(dt^4): 3e-8 at dt 0.01
  for (const auto& [dt, tol] : {std::pair{0.01, 1e-7}, std::pair{0.001, 1e-11}}) {
    SCOPED_TRACE(dt);
    test::ScalarRun r = glider(1.0, {0.05, 0.03}, 1e-3);
    ASSERT_EQ(r.state.mode, (std::vector<double>{-1, -1}));  // both ahead: pulling
    r.run(dt, std::int64_t(std::llround(0.3 / dt)));
    ASSERT_EQ(r.rec.events.size(), 2u);
    // foot 1 (gx = 0.03) is passed first; each switches where its own tilt is eps past 0
    for (const auto& [k, foot, gx] : {std::tuple{0, 1, 0.03}, std::tuple{1, 0, 0.05}}) {
      const test::Event& e = r.rec.events[std::size_t(k)];
      EXPECT_EQ(e.foot, foot);
      EXPECT_EQ(e.kind, EventKind::push);
      EXPECT_NEAR(e.t, switch_time(1.0, gx, 1e-3), tol);
    }
    EXPECT_EQ(r.state.mode, (std::vector<double>{1, 1}));
  }
  // the band's meaning: foot 0 switches eps l = 1.48e-3 past x = gx, where x' = exp(-10 t) = 0.5, so
  // about 3.0e-3 later than on the sign (t = ln 2 / 10 at v0 = 1, where x = 0.05 exactly)
  EXPECT_NEAR(switch_time(1.0, 0.05, 1e-3) - std::log(2.0) / 10, 3.0e-3, 1e-4);
}

TEST(Stepper, StepSwitchesOnTheSign) {
  test::ScalarRun r = glider(1.0, {0.05}, 0.0);
  r.run(0.01, 30);
  ASSERT_EQ(r.rec.events.size(), 1u);
  EXPECT_EQ(r.rec.events[0].kind, EventKind::push);
  EXPECT_NEAR(r.rec.events[0].t, std::log(2.0) / 10, 1e-8);  // x(t) = 0.05 exactly there
}

TEST(Stepper, AFootTiltedLessThanTheBandKeepsItsMode) {
  // x(inf) = 0.1 v0 = 0.05004: by t = 1 the body point is 3.8e-5 past the ground point (x passes
  // it at t = 0.71), a tilt of 6e-5 (l = y = 0.6), inside the band of 1e-3; the sign rule switches
  test::ScalarRun held = glider(0.5004, {0.05}, 1e-3);
  held.run(0.01, 100);
  EXPECT_TRUE(held.rec.events.empty());
  EXPECT_EQ(held.state.mode[0], -1.0);
  test::ScalarRun sign = glider(0.5004, {0.05}, 0.0);
  sign.run(0.01, 100);
  ASSERT_EQ(sign.rec.events.size(), 1u);
  EXPECT_EQ(sign.state.mode[0], 1.0);
}

TEST(Stepper, KinkEventsFireWherePhiBreaks) {
  // Phi breaks at l = l_min = 1 (either mode) and at its peak: l_c = 1.9 pushing, l_min + Delta
  // = 1.1 pulling (Delta = l_max - l_c = 0.1). Every kink event must sit on one of them, to the
  // Hermite root's accuracy, and never twice at one time for one foot (no re-firing at 0).
  const Model m = walker_model();
  KinkProbe k = walker_kinks(0.01, 1000, true);  // to t = 10
  ASSERT_GE(k.hits.size(), 10u);
  int at_min = 0, at_peak = 0;
  for (std::size_t i = 0; i < k.hits.size(); ++i) {
    const KinkProbe::Hit& h = k.hits[i];
    const double peak = h.mode > 0 ? m.l_c : m.l_min + (m.l_max - m.l_c);
    const double d = std::min(std::abs(h.l - m.l_min), std::abs(h.l - peak));
    EXPECT_LT(d, 1e-9) << "t = " << h.t << " foot " << h.foot << " l = " << h.l;
    (std::abs(h.l - m.l_min) < 1e-9 ? at_min : at_peak)++;
    for (std::size_t j = 0; j < i; ++j)
      if (k.hits[j].foot == h.foot) {
        EXPECT_GT(h.t - k.hits[j].t, 1e-6) << "refired at t = " << h.t;
      }
  }
  EXPECT_GT(at_peak, 0);
  std::printf("kinks to t = 10: %zu (%d at l_min, %d at the peak), other events %d\n", k.hits.size(), at_min,
              at_peak, k.others);
  // ignored: none reported, and the other events are the same in number
  const KinkProbe off = walker_kinks(0.01, 1000, false);
  EXPECT_TRUE(off.hits.empty());
  EXPECT_EQ(off.others, k.others);
}

TEST(Stepper, ALaneOnAKinkStepsOnWithoutRefiring) {
  // A point mass on one vertical pushing foot with l = l_c exactly (the peak): the foot sits on
  // the kink at the step's start; the step must end on time with at most one kink event.
  Model m = walker_model();
  m.feet = 1;
  BatchStorage<double> b(1);
  b.gx = {0.0};
  b.gy = {0.0};
  b.mode = {1.0};
  b.att = {1.0};
  b.fmax = {2.0};
  b.lanes.body = {0.0, m.l_c, 0.0, 0.0, 0.3, 0.0, 0.0};
  b.lanes.alive = 1.0;
  const LaneParams<double> p = test::params_of(m);
  StepConfig cfg;
  cfg.report_kinks = true;
  KinkProbe probe{&p, &b, 1, {}, 0};
  const Feet<double> f = b.view();
  const EventScratch<double> ev = b.scratch();
  const FlatTerrain ter{};
  prime_events(p, 1, f, ter, b.lanes, ev);
  ev.gKp[0] = 0.0;  // exactly on the kink
  step(p, 1, f, ter, cfg, b.lanes, ev, 0.01, 0.01, probe);
  EXPECT_EQ(b.lanes.t, 0.01);
  EXPECT_LE(probe.hits.size(), 1u);
  EXPECT_GT(b.lanes.body.y, m.l_c);  // it moved on up, off the kink
}

}  // namespace
}  // namespace podia
