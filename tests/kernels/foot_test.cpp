// kernels/foot.hpp: Phi, the active force in both modes, the total force F = F_a - k_p (l - l_o),
// the body-point geometry and the foot offsets, with the paper's lengths
// l_min = 1, l_max = 2, l_o = 1.5, l_c = 1.9 (L = 1, Delta = 0.1, L - Delta = 0.9).
#include "kernels/foot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "kernels/body.hpp"
#include "kernels/events.hpp"

namespace podia {
namespace {

constexpr double tol = 1e-12;

LaneParams<double> params_of(const Model& m) {
  const Model* mp = &m;
  return load_params<double>(&mp);
}

TEST(Foot, PhiHasItsThreePieces) {
  const LaneParams<double> p = params_of(Model{});
  // rising ramp s / 0.9 on [0, 0.9)
  EXPECT_NEAR(phi(0.0, p), 0.0, tol);
  EXPECT_NEAR(phi(0.45, p), 0.5, tol);
  EXPECT_NEAR(phi(0.3, p), 1.0 / 3.0, tol);
  // peak 1 at s = L - Delta = 0.9
  EXPECT_NEAR(phi(0.9, p), 1.0, tol);
  // falling ramp (1 - s) / 0.1 on [0.9, 1)
  EXPECT_NEAR(phi(0.95, p), 0.5, tol);
  EXPECT_NEAR(phi(0.99, p), 0.1, 1e-11);
  EXPECT_NEAR(phi(1.0, p), 0.0, tol);
  // zero outside [0, L]
  EXPECT_EQ(phi(-0.2, p), 0.0);
  EXPECT_EQ(phi(1.3, p), 0.0);
  EXPECT_EQ(phi(-1e-9, p), 0.0);
}

/// Phi of a foot of length l in mode m, from docs/model.md's pieces written out in the lengths:
/// pushing (l - l_min) / (l_c - l_min) up to l_c, then (l_max - l) / (l_max - l_c); pulling
/// (l - l_min) / Delta up to l_min + Delta, then (l_max - l) / (L - Delta); 0 outside (l_min, l_max).
double phi_by_hand(double l, double m) {
  if (l <= 1.0 || l >= 2.0) return 0.0;
  if (m > 0) return l < 1.9 ? (l - 1.0) / 0.9 : (2.0 - l) / 0.1;
  return l < 1.1 ? (l - 1.0) / 0.1 : (2.0 - l) / 0.9;
}

TEST(Foot, HeldPiecesAreTheLinesOfPhiAndAgreeWithItOnTheirOwnPiece) {
  // held_profile is what moves the body (foot_load); active_profile is what the outputs report
  // (trajectory.csv's fa_n, the grip loads): one source, the same bits on a foot's own piece
  const LaneParams<double> p = params_of(Model{});
  for (const double m : {1.0, -1.0})
    for (int i = 0; i <= 280; ++i) {
      const double l = 0.6 + i * 0.005, s = m * (l - 1.5) + 0.5;
      SCOPED_TRACE(testing::Message() << "m " << m << " l " << l);
      EXPECT_NEAR(active_profile(l, m, p), phi_by_hand(l, m), tol);
      EXPECT_EQ(held_profile(l, m, 0.0, p), active_profile(l, m, p));  // seg 0: Phi as written
      EXPECT_EQ(held_profile(l, m, 1.0, p), 0.0);                      // the zero piece
      EXPECT_NEAR(held_profile(l, m, 2.0, p), s / 0.9, tol);           // the rising line, extended
      EXPECT_NEAR(held_profile(l, m, 3.0, p), (1.0 - s) / 0.1, tol);   // the falling line, extended
      // the piece the stepper holds the foot on (its kink functions' signs: kernels/events.hpp)
      const double piece = kink_piece(l - p.l_min, lane::fms(s, p.inv_rise, (p.L - s) * p.inv_fall));
      if (s < 1.0) EXPECT_EQ(held_profile(l, m, piece, p), active_profile(l, m, p));
    }
}

TEST(Foot, PushForcePeaksAtLcAndRampsLinearly) {
  const LaneParams<double> p = params_of(Model{});
  const double fmax = 2.0, push = +1.0;
  // F_a = F_max Phi(l - l_min)
  EXPECT_NEAR(active_force(1.9, push, fmax, p), fmax, tol);                // l = l_c: the peak
  EXPECT_NEAR(active_force(1.45, push, fmax, p), fmax * 0.45 / 0.9, tol);  // rising: 0.45 / 0.9
  EXPECT_NEAR(active_force(1.18, push, fmax, p), fmax * 0.18 / 0.9, tol);
  EXPECT_NEAR(active_force(1.95, push, fmax, p), fmax * 0.05 / 0.1, tol);  // falling: (1 - 0.95) / 0.1
  EXPECT_NEAR(active_force(1.0, push, fmax, p), 0.0, tol);                 // l_min
  EXPECT_NEAR(active_force(2.0, push, fmax, p), 0.0, tol);                 // l_max
  EXPECT_EQ(active_force(0.8, push, fmax, p), 0.0);                        // shorter than l_min
  EXPECT_EQ(active_force(2.3, push, fmax, p), 0.0);                        // longer than l_max
  // linear in F_max
  EXPECT_NEAR(active_force(1.45, push, 0.7, p), 0.7 * 0.5, tol);
}

TEST(Foot, PullForcePeaksAtOnePointOneAndIsNegative) {
  const LaneParams<double> p = params_of(Model{});
  const double fmax = 1.5, pull = -1.0;
  // F_a = -F_max Phi(l_max - l): the peak at l_max - 0.9 = 1.1
  EXPECT_NEAR(active_force(1.1, pull, fmax, p), -fmax, tol);
  EXPECT_NEAR(active_force(1.55, pull, fmax, p), -fmax * 0.45 / 0.9, tol);  // s = 2 - 1.55 = 0.45
  EXPECT_NEAR(active_force(1.8, pull, fmax, p), -fmax * 0.2 / 0.9, tol);    // s = 0.2
  EXPECT_NEAR(active_force(1.05, pull, fmax, p), -fmax * 0.05 / 0.1, tol);  // s = 0.95, falling
  EXPECT_NEAR(active_force(2.0, pull, fmax, p), 0.0, tol);                  // l_max: s = 0
  EXPECT_NEAR(active_force(1.0, pull, fmax, p), 0.0, tol);                  // l_min: s = L
  EXPECT_EQ(active_force(0.9, pull, fmax, p), 0.0);
  EXPECT_EQ(active_force(2.2, pull, fmax, p), 0.0);
}

TEST(Foot, OtherLengthsMoveThePeaks) {
  // l_min = 0.5, l_max = 2.5, l_c = 2.0: L = 2, Delta = 0.5, rise over L - Delta = 1.5.
  Model m;
  m.l_min = 0.5;
  m.l_max = 2.5;
  m.l_c = 2.0;
  const LaneParams<double> p = params_of(m);
  EXPECT_NEAR(active_force(2.0, 1.0, 1.0, p), 1.0, tol);    // push peak at l_c
  EXPECT_NEAR(active_force(1.25, 1.0, 1.0, p), 0.5, tol);   // s = 0.75 of 1.5
  EXPECT_NEAR(active_force(2.25, 1.0, 1.0, p), 0.5, tol);   // (2 - 1.75) / 0.5
  EXPECT_NEAR(active_force(1.0, -1.0, 1.0, p), -1.0, tol);  // pull peak at l_max - 1.5 = 1.0
}

/// Total force of one vertical attached foot of length l, read off body_rates:
/// the body sits at (0, l) over G = (0, 0), so mu y'' = F - mg with vy = 0, i.e. F = mu y'' + mg.
double total_force(const Model& m, double l, double mode, double fmax) {
  const LaneParams<double> p = params_of(m);
  BatchStorage<double> b(1);
  b.gx[0] = 0;
  b.gy[0] = 0;
  b.mode[0] = mode;
  b.att[0] = 1;
  b.fmax[0] = fmax;
  const Body<double> s{0.0, l, 0.0, 0.0, 0.0, 0.0, 0.0};
  foot_amplitudes(p, 0, b.view());  // what prime_events does before a run
  const Body<double> r = body_rates(p, 1, b.view(), s);
  EXPECT_EQ(r.vx, 0.0);  // a vertical foot has no x force
  return r.vy * m.mu() + m.mg;
}

TEST(Foot, TotalForceIsActiveMinusPassiveSpring) {
  Model m;
  m.feet = 1;
  m.spacing = 0;
  m.mg = 1;
  m.gamma = 10;
  // push, l = 1.45, F_max = 2: F_a = 2 * 0.5 = 1, passive -(1.45 - 1.5) = +0.05 -> F = 1.05
  EXPECT_NEAR(total_force(m, 1.45, 1.0, 2.0), 1.05, 1e-12);
  // push at l_c = 1.9: F = 2 - 0.4 = 1.6
  EXPECT_NEAR(total_force(m, 1.9, 1.0, 2.0), 1.6, 1e-12);
  // pull, l = 1.1, F_max = 2: F = -2 - (1.1 - 1.5) = -1.6
  EXPECT_NEAR(total_force(m, 1.1, -1.0, 2.0), -1.6, 1e-12);
  // the rest length with no active force: F = 0
  EXPECT_NEAR(total_force(m, 1.5, 1.0, 0.0), 0.0, 1e-12);
  // k_p scales only the spring: k_p = 3, l = 1.8, F_max = 0: F = -3 * 0.3 = -0.9
  m.kp = 3;
  EXPECT_NEAR(total_force(m, 1.8, 1.0, 0.0), -0.9, 1e-12);
}

TEST(Foot, GeometryOfABodyPoint) {
  // beta with cos = 0.6, sin = 0.8, d_n = 2: P = (1 + 1.2, 2 + 1.6); G = (0.2, 0.6) -> v = (2, 3)
  const FootGeometry<double> g = foot_geometry(1.0, 2.0, 0.6, 0.8, 2.0, 0.2, 0.6);
  EXPECT_NEAR(g.ox, 1.2, tol);
  EXPECT_NEAR(g.oy, 1.6, tol);
  EXPECT_NEAR(g.px, 2.2, tol);
  EXPECT_NEAR(g.py, 3.6, tol);
  EXPECT_NEAR(g.vx, 2.0, tol);
  EXPECT_NEAR(g.vy, 3.0, tol);
  EXPECT_NEAR(g.l, std::sqrt(13.0), tol);
}

TEST(Foot, OffsetsAreCentredAndSpacedByD) {
  Model m;
  m.spacing = 1.0;
  const LaneParams<double> p = params_of(m);
  // d_n = (n - (N-1)/2) d
  EXPECT_EQ(foot_offset(0, 10, p), -4.5);
  EXPECT_EQ(foot_offset(9, 10, p), 4.5);
  EXPECT_EQ(foot_offset(4, 10, p), -0.5);
  EXPECT_EQ(foot_offset(0, 1, p), 0.0);
  EXPECT_EQ(foot_offset(0, 2, p), -0.5);
  m.spacing = 0.0;  // the point mass
  EXPECT_EQ(foot_offset(1, 2, params_of(m)), 0.0);
  m.feet = 10;
  m.spacing = 1.0;
  EXPECT_EQ(m.offset(0), -4.5);  // Model::offset agrees
}

TEST(Foot, BiasScalesThePushAndPullPeaksApart) {
  Model m;
  const LaneParams<double> p0 = params_of(m);
  // b = 0: the peak is F_max itself, to the bit, for any F_max and both modes
  for (double fmax : {1.0, 1.35, 0.1 + 0.2, 2.0 / 3.0}) {
    EXPECT_EQ(peak_force(fmax, 1.0, p0), fmax);
    EXPECT_EQ(peak_force(fmax, -1.0, p0), fmax);
  }
  m.bias = 0.25;
  const LaneParams<double> p = params_of(m);
  EXPECT_NEAR(peak_force(2.0, 1.0, p), 2.5, tol);   // F_push = F_max (1 + b)
  EXPECT_NEAR(peak_force(2.0, -1.0, p), 1.5, tol);  // F_pull = F_max (1 - b)
  // the amplitudes foot_load reads: att (m F_max (1 + m b)), per foot
  BatchStorage<double> b(3);
  b.fmax = {2.0, 2.0, 0.8};
  b.mode = {1.0, -1.0, -1.0};
  b.att = {1.0, 1.0, 0.0};
  const Feet<double> f = b.view();
  for (int n = 0; n < 3; ++n) foot_amplitudes(p, n, f);
  EXPECT_NEAR(b.amp[0], 2.5, tol);
  EXPECT_NEAR(b.amp[1], -1.5, tol);
  EXPECT_EQ(b.amp[2], 0.0);  // detached
  // the active force at the pull peak l = 1.1 is -F_pull
  EXPECT_NEAR(active_force(1.1, -1.0, peak_force(2.0, -1.0, p), p), -1.5, tol);
}

}  // namespace
}  // namespace podia
