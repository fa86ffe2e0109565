// kernels/standing_foot.hpp: the standing foot against closed forms (no active force: a damped
// oscillator), its symmetry without weight, its stalls, its order in dt, and the paper's claim
// (under weight, extension from l_min to l_max takes longer than contraction).
#include "kernels/standing_foot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

namespace {

using namespace podia::standing;

struct FootRun {
  State<double> end;
  std::vector<Switch<double>> sw;
  std::vector<Cycle<double>> cyc;
};

FootRun run(const Params<double>& p, double t_end, double dt) {
  FootRun r;
  State<double> s;
  s.l = p.l_min;
  r.end = integrate(p, s, t_end, dt, r.sw);
  r.cyc = cycles(r.sw);
  return r;
}

// mu x'' + x' + x = 0 with x = l - (l_o - mg), x(0) = l_min - l_eq, x'(0) = 0
double closed_form(const Params<double>& p, double t) {
  const double mu = p.mu(), x0 = p.l_min - (p.l_o - p.mg);
  const std::complex<double> d = std::sqrt(std::complex<double>(1 - 4 * mu, 0));
  const std::complex<double> r1 = (-1.0 + d) / (2 * mu), r2 = (-1.0 - d) / (2 * mu);
  const std::complex<double> A = -r2 * x0 / (r1 - r2), B = r1 * x0 / (r1 - r2);
  return (p.l_o - p.mg) + (A * std::exp(r1 * t) + B * std::exp(r2 * t)).real();
}

TEST(StandingFoot, NoActiveForceIsADampedOscillator) {
  for (double gamma : {0.6, 1.0, 3.0}) {  // under-, over- and critically-near damped (mu = 0.5, 0.3, 0.1)
    Params<double> p;
    p.f_max = 0;
    p.mg = 0.3;
    p.gamma = gamma;
    for (double t : {0.5, 2.0, 6.0}) {
      const FootRun r = run(p, t, 1e-3);
      EXPECT_NEAR(r.end.l, closed_form(p, t), 1e-10) << "gamma " << gamma << " t " << t;
      EXPECT_NEAR(r.end.t, t, 1e-12);
      EXPECT_TRUE(r.sw.empty());  // it rises towards l_o - mg = 1.2 and never reaches l_max
    }
  }
}

TEST(StandingFoot, PhiIsThePapersProfile) {
  const Params<double> p;
  EXPECT_DOUBLE_EQ(phi(p, 1.0, true), 0);
  EXPECT_NEAR(phi(p, 1.45, true), 0.5, 1e-12);
  EXPECT_NEAR(phi(p, 1.9, true), 1, 1e-12);
  EXPECT_NEAR(phi(p, 1.95, true), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(phi(p, 2.0, true), 0);
  EXPECT_NEAR(phi(p, 1.1, false), -1, 1e-12);  // the pull peak at l_min + Delta
  EXPECT_NEAR(phi(p, 1.55, false), -0.5, 1e-12);
  EXPECT_NEAR(phi(p, 1.05, false), -0.5, 1e-12);
  // the symmetry Phi_push(ell) = -Phi_pull(ell), ell = l - l_min pushing, l_max - l pulling
  for (double ell = 0.01; ell < 1; ell += 0.07)
    EXPECT_NEAR(phi(p, 1 + ell, true), -phi(p, 2 - ell, false), 1e-12);
}

// The time from rest at l_max (pulling) to l_min.
double contraction_from_rest(const Params<double>& p) {
  State<double> s;
  s.l = p.l_max;
  s.push = false;
  std::vector<Switch<double>> sw;
  integrate(p, s, 20.0, 1e-3, sw);
  return sw.empty() ? NAN : sw[0].t;
}

TEST(StandingFoot, WithoutWeightExtensionAndContractionFromRestTakeTheSameTime) {
  // mg -> 0 at fixed mu = 0.15: the equation in ell (ell = l - l_min pushing, l_max - l
  // pulling) is the same both ways, so from rest the two strokes take the same time. (In a
  // cycle they differ even without weight: the hard stop zeroes l' at l_min, while the foot
  // reaches l_max moving and overshoots before it contracts.)
  Params<double> p;
  p.mg = 1e-9;
  p.gamma = p.mg / 0.15;
  const FootRun r = run(p, 30, 1e-3);
  ASSERT_GE(r.cyc.size(), 3u);
  EXPECT_NEAR(r.cyc[0].extension, contraction_from_rest(p), 1e-6);
  // with weight, from rest too, extension is the slower
  const Params<double> w;
  EXPECT_GT(run(w, 30, 1e-3).cyc[0].extension, contraction_from_rest(w) + 0.5);
}

TEST(StandingFoot, UnderWeightExtensionIsSlowerThanContraction) {
  // the stand case: mg = 0.3, gamma = 2, F_max = 2 (docs/model.md)
  const Params<double> p;
  const FootRun r = run(p, 40, 1e-3);
  ASSERT_GE(r.cyc.size(), 10u);
  for (const auto& c : r.cyc) {
    EXPECT_GT(c.extension, c.contraction);
    EXPECT_NEAR(c.extension, 2.00273, 1e-4);    // an independent Euler integration at h = 1e-4 gives 2.0026
    EXPECT_NEAR(c.contraction, 1.10940, 1e-4);  // ... and 1.1093
  }
  // heavier, the extension slows further and the contraction speeds up
  Params<double> h = p;
  h.mg = 0.4;
  h.gamma = 0.4 / p.mu();
  const FootRun rh = run(h, 40, 1e-3);
  ASSERT_FALSE(rh.cyc.empty());
  EXPECT_GT(rh.cyc.back().extension, r.cyc.back().extension);
  EXPECT_LT(rh.cyc.back().contraction, r.cyc.back().contraction);
}

TEST(StandingFoot, EventLocationKeepsFourthOrder) {
  const Params<double> p;
  const double e1 = run(p, 8, 4e-3).cyc[0].extension, e2 = run(p, 8, 2e-3).cyc[0].extension,
               e3 = run(p, 8, 1e-3).cyc[0].extension;
  const double d1 = std::abs(e1 - e2), d2 = std::abs(e2 - e3);
  EXPECT_LT(d2, 1e-8);
  EXPECT_GT(d1 / std::max(d2, 1e-16), 8.0);  // ~16 for fourth order
}

TEST(StandingFoot, StallsAreStalls) {
  // too heavy: the net force at rest at l_min is k_p (l_o - l_min) - mg < 0; the hard stop holds it
  Params<double> heavy;
  heavy.mg = 0.6;
  const FootRun rh = run(heavy, 10, 1e-3);
  EXPECT_TRUE(rh.sw.empty());
  EXPECT_DOUBLE_EQ(rh.end.l, heavy.l_min);
  // overdamped (gamma = 50: mu = 0.006): it rises to where F_max Phi balances spring and weight,
  // short of l_max: 2 (2 - l) / 0.1 = l - 1.5 + 0.3  ->  l = 41.2 / 21
  Params<double> damped;
  damped.gamma = 50;
  const FootRun rd = run(damped, 20, 1e-3);
  EXPECT_TRUE(rd.sw.empty());
  EXPECT_NEAR(rd.end.l, 41.2 / 21, 1e-9);
}

TEST(StandingFoot, TheHardStopNeverLetsTheFootBelowLmin) {
  Params<double> p;
  std::vector<Switch<double>> sw;
  std::vector<State<double>> trace;
  State<double> s;
  s.l = p.l_min;
  integrate(p, s, 20.0, 1e-3, sw, &trace, 1);
  for (const auto& x : trace) EXPECT_GE(x.l, p.l_min - 1e-12);
  ASSERT_GE(sw.size(), 2u);
  EXPECT_FALSE(sw[0].to_push);  // first l_max (pull), then l_min (push)
  EXPECT_TRUE(sw[1].to_push);
}

TEST(StandingFoot, FloatAgreesWithDouble) {
  const Params<double> pd;
  Params<float> pf;
  State<float> s;
  s.l = pf.l_min;
  std::vector<Switch<float>> sw;
  integrate(pf, s, 10.0f, 1e-3f, sw);
  const auto cf = cycles(sw);
  const FootRun rd = run(pd, 10, 1e-3);
  ASSERT_FALSE(cf.empty());
  EXPECT_NEAR(cf[0].extension, rd.cyc[0].extension, 1e-3);
  EXPECT_NEAR(cf[0].contraction, rd.cyc[0].contraction, 1e-3);
}

}  // namespace
