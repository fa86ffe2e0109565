// kernels/terrain.hpp: heights of each profile and the ray a foot is planted along, on flat
// ground (closed form), wavy ground (a root of the surface equation, and the first one) and
// stairs (treads and risers), plus the SIMD ray agreeing with the scalar one lane by lane.
#include "kernels/terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "kernels/events.hpp"
#include "support.hpp"

namespace podia {
namespace {

constexpr double pi = std::numbers::pi;

TEST(Terrain, Heights) {
  const FlatTerrain flat;
  EXPECT_EQ(flat.height(3.7), 0.0);
  const WavyTerrain wavy{0.2, 1.0};
  EXPECT_NEAR(wavy.height(0.25), 0.2, 1e-15);   // crest: sin(pi/2)
  EXPECT_NEAR(wavy.height(0.75), -0.2, 1e-15);  // trough
  EXPECT_NEAR(wavy.height(0.5), 0.0, 1e-15);
  EXPECT_NEAR(wavy.height(0.125), 0.2 * std::sqrt(0.5), 1e-15);
  const WavyTerrain longw{0.3, 5.0};
  for (double x : {-7.3, -1.0, 0.0, 0.4, 1.25, 3.3, 12.0})
    EXPECT_NEAR(longw.height(x), 0.3 * std::sin(2 * pi * x / 5.0), 1e-15) << x;
  const StairsTerrain st{1.0, 0.25, 4.0};  // y = h floor(x / w)
  EXPECT_EQ(st.height(0.0), 0.0);
  EXPECT_EQ(st.height(0.999), 0.0);
  EXPECT_EQ(st.height(1.0), 0.25);
  EXPECT_EQ(st.height(2.5), 0.5);
  EXPECT_EQ(st.height(-0.5), -0.25);
  const StairsTerrain wide{5.0, 0.5, 4.0};
  EXPECT_EQ(wide.height(4.9), 0.0);
  EXPECT_EQ(wide.height(5.1), 0.5);
  EXPECT_EQ(wide.height(12.0), 1.0);
}

TEST(Terrain, FlatSwingRayHasTheClosedForm) {
  // From P, along (e sin dtheta, -cos dtheta): l+ = P.y / cos dtheta, G.x = P.x + e l+ sin dtheta.
  for (double e : {1.0, -1.0}) {
    Model m;
    m.direction = e;
    const LaneParams<double> p = test::params_of(m);
    const double px = 0.3, py = 1.2;
    const double s = swing_ray(p, FlatTerrain{}, px, py);
    const double lplus = py / std::cos(pi / 6);
    EXPECT_NEAR(s, lplus, 1e-14);
    EXPECT_NEAR(px + s * p.e * p.sin_dtheta, px + e * lplus * std::sin(pi / 6), 1e-14);
    EXPECT_NEAR(py - s * p.cos_dtheta, 0.0, 1e-14);
  }
  // A ray that does not point down never lands (returns more than the reach).
  EXPECT_GT(FlatTerrain{}.ray(0.0, 1.0, 1.0, 0.0, 2.0), 2.0);
  EXPECT_GT(FlatTerrain{}.ray(0.0, 1.0, 0.0, 0.5, 2.0), 2.0);
}

/// f(s) = py + s uy - a sin(k (px + s ux)): positive above the surface.
double wavy_gap(const WavyTerrain& w, double px, double py, double ux, double uy, double s) {
  return py + s * uy - w.amplitude * std::sin(2 * pi / w.wavelength * (px + s * ux));
}

/// Every sign change of f along [0, reach], by dense sampling (roots of the surface equation).
std::vector<double> crossings(const WavyTerrain& w, double px, double py, double ux, double uy,
                              double reach) {
  std::vector<double> out;
  const int n = 200000;
  double prev = wavy_gap(w, px, py, ux, uy, 0.0);
  for (int i = 1; i <= n; ++i) {
    const double s = reach * i / n;
    const double g = wavy_gap(w, px, py, ux, uy, s);
    if ((prev > 0) != (g > 0)) out.push_back(s);
    prev = g;
  }
  return out;
}

TEST(Terrain, WavyRayFindsTheFirstRoot) {
  struct Ray {
    double a, lambda, px, py, angle;
  };
  // The third and fourth rays are shallow: they meet the surface three times within reach 2,
  // so returning a later root (or the deepest point) would fail.
  const std::vector<Ray> rays = {{0.2, 1.0, 0.1, 1.0, pi / 6},   {0.3, 5.0, 0.0, 1.0, -pi / 6},
                                 {0.3, 1.0, 0.3, 0.45, 1.3},     {0.3, 1.0, 0.0, 0.5, 1.2},
                                 {0.2, 1.0, -2.37, 1.1, pi / 6}, {0.2, 1.0, 7.61, 0.9, -pi / 6}};
  int multi = 0;
  for (const Ray& r : rays) {
    const WavyTerrain w{r.a, r.lambda};
    const double ux = std::sin(r.angle), uy = -std::cos(r.angle), reach = 2.0;
    const double s = w.ray(r.px, r.py, ux, uy, reach);
    const std::vector<double> roots = crossings(w, r.px, r.py, ux, uy, reach);
    ASSERT_FALSE(roots.empty());
    multi += roots.size() > 1;
    // a root of the surface equation, to rounding
    EXPECT_NEAR(wavy_gap(w, r.px, r.py, ux, uy, s), 0.0, 1e-12) << r.px;
    // and the first: the sampled first sign change lies within one sample of it
    EXPECT_NEAR(s, roots.front(), 2.0 / 200000 + 1e-12) << r.px;
    // the ray stays above the surface before it
    for (int i = 0; i < 1000; ++i) EXPECT_GT(wavy_gap(w, r.px, r.py, ux, uy, s * i / 1000.0), 0.0);
  }
  EXPECT_GE(multi, 2);  // the test has rays where a later root exists
}

TEST(Terrain, WavySimdRayEqualsScalarLaneByLane) {
  using B = xsimd::batch<double>;
  constexpr std::size_t W = B::size;
  const WavyTerrain w{0.3, 1.0};
  alignas(64) double px[W], py[W], out[W];
  for (std::size_t i = 0; i < W; ++i) {
    px[i] = 0.37 * double(i) - 0.2;
    py[i] = 0.45 + 0.3 * double(i);
  }
  const double ux = std::sin(1.3), uy = -std::cos(1.3);
  const B s = w.ray(B::load_aligned(px), B::load_aligned(py), B(ux), B(uy), B(2.0));
  s.store_aligned(out);
  for (std::size_t i = 0; i < W; ++i) EXPECT_EQ(out[i], w.ray(px[i], py[i], ux, uy, 2.0)) << i;
}

TEST(Terrain, StairsRayLandsOnATread) {
  const StairsTerrain st{1.0, 0.5, 4.0};
  const double ux = 0.5, uy = -std::sqrt(0.75);  // theta+ = pi/6, going +x
  // From (0.2, 1.0): reaches y = 0 at x = 0.2 + 1 * tan(pi/6) = 0.777 < 1, tread 0.
  double s = st.ray(0.2, 1.0, ux, uy, 2.0);
  EXPECT_NEAR(s, 1.0 / std::sqrt(0.75), 1e-14);
  EXPECT_NEAR(0.2 + s * ux, 0.2 + std::tan(pi / 6), 1e-14);
  // From (0.8, 0.9): crosses x = 1 at y = 0.9 - 0.2 tan(60 deg)... = 0.9 - 0.4 * 0.866 = 0.554 > 0.5,
  // above the riser; lands on tread 1 (y = 0.5) at x = 0.8 + 0.4 tan(pi/6) = 1.031.
  s = st.ray(0.8, 0.9, ux, uy, 2.0);
  EXPECT_NEAR(0.9 + s * uy, 0.5, 1e-14);
  EXPECT_NEAR(0.8 + s * ux, 0.8 + 0.4 * std::tan(pi / 6), 1e-14);
  // Going -x (down the stairs) from (1.2, 0.9): passes x = 1 at y = 0.554 and lands on tread 0
  // at x = 1.2 - 0.9 tan(pi/6) = 0.680.
  s = st.ray(1.2, 0.9, -ux, uy, 2.0);
  EXPECT_NEAR(0.9 + s * uy, 0.0, 1e-14);
  EXPECT_NEAR(1.2 - s * ux, 1.2 - 0.9 * std::tan(pi / 6), 1e-14);
  // Straight down
  EXPECT_NEAR(st.ray(1.5, 2.0, 0.0, -1.0, 3.0), 1.5, 1e-14);
}

TEST(Terrain, StairsRayMeetsARiser) {
  const StairsTerrain st{1.0, 0.5, 4.0};
  const double ux = 0.5, uy = -std::sqrt(0.75);
  // From (0.8, 0.6): tread 0 would be reached at x = 0.8 + 0.6 tan(pi/6) = 1.146 > 1, so the ray
  // leaves cell 0 first, at x = 1, s = 0.2 / 0.5 = 0.4, y = 0.6 - 0.4 cos(pi/6) = 0.2536 < 0.5:
  // it hits the riser (the wall x = 1, between y = 0 and 0.5).
  const double s = st.ray(0.8, 0.6, ux, uy, 2.0);
  EXPECT_NEAR(s, 0.4, 1e-14);
  EXPECT_NEAR(0.8 + s * ux, 1.0, 1e-14);
  const double gy = 0.6 + s * uy;
  EXPECT_NEAR(gy, 0.6 - 0.4 * std::sqrt(0.75), 1e-14);
  EXPECT_GT(gy, 0.0);
  EXPECT_LT(gy, 0.5);
  // The same ray on wide, low stairs (riser 0.1) clears the riser and lands on tread 1.
  const StairsTerrain low{1.0, 0.1, 4.0};
  const double s2 = low.ray(0.8, 0.6, ux, uy, 2.0);
  EXPECT_NEAR(0.6 + s2 * uy, 0.1, 1e-14);
  EXPECT_GT(0.8 + s2 * ux, 1.0);
}

TEST(Terrain, StairsRayThatMeetsNothingWithinReach) {
  const StairsTerrain st{1.0, 0.5, 4.0};
  EXPECT_GT(st.ray(0.2, 3.0, 0.5, -std::sqrt(0.75), 2.0), 2.0);
  EXPECT_GT(st.ray(0.2, 1.0, 0.5, 0.1, 2.0), 2.0);  // pointing up
}

/// The tent (0, 0), (1, 1), (2, 0), level beyond its ends.
ProfileTerrain tent() {
  return {std::make_shared<const std::vector<double>>(std::vector<double>{0.0, 1.0, 2.0}),
          std::make_shared<const std::vector<double>>(std::vector<double>{0.0, 1.0, 0.0})};
}

TEST(Terrain, ProfileHeightsArePiecewiseLinearAndLevelBeyondTheEnds) {
  const ProfileTerrain t = tent();
  EXPECT_EQ(t.height(0.5), 0.5);
  EXPECT_EQ(t.height(1.0), 1.0);
  EXPECT_EQ(t.height(1.5), 0.5);
  EXPECT_EQ(t.height(0.0), 0.0);
  EXPECT_EQ(t.height(2.0), 0.0);
  EXPECT_EQ(t.height(-3.0), 0.0);
  EXPECT_EQ(t.height(7.0), 0.0);
}

TEST(Terrain, ProfileRayIsTheExactCrossingOfTheFirstSegmentItMeets) {
  const ProfileTerrain t = tent();
  // straight down onto the rising side: y = x at x = 0.5
  EXPECT_NEAR(t.ray(0.5, 2.0, 0.0, -1.0, 4.0), 1.5, 1e-15);
  // from (-0.5, 1) along (0.6, -0.8): over the level part until x = 0 (s = 5/6, y = 1/3), then
  // onto y = x: 1 - 0.8 s = -0.5 + 0.6 s, s = 1.5 / 1.4
  EXPECT_NEAR(t.ray(-0.5, 1.0, 0.6, -0.8, 4.0), 1.5 / 1.4, 1e-14);
  // from (-0.5, 0.3) along (0.6, -0.8): lands on the level part first, at s = 0.375
  EXPECT_NEAR(t.ray(-0.5, 0.3, 0.6, -0.8, 4.0), 0.375, 1e-15);
  // leftwards from (2.5, 1.2) along (-0.6, -0.8): level until x = 2 (s = 5/6, y = 8/15), then
  // y = 2 - x: 1.2 - 0.8 s = 2 - 2.5 + 0.6 s, s = 1.7 / 1.4
  EXPECT_NEAR(t.ray(2.5, 1.2, -0.6, -0.8, 4.0), 1.7 / 1.4, 1e-14);
  // the ray that passes over the peak lands on the far side: from (0.2, 1.5) along (0.6, -0.8):
  // y = x would need 1.5 - 0.8 s = 0.2 + 0.6 s, s = 1.3 / 1.4 at x = 0.757 < 1: the near side
  EXPECT_NEAR(t.ray(0.2, 1.5, 0.6, -0.8, 4.0), 1.3 / 1.4, 1e-14);
  // nothing within reach, or a ray that does not point down
  EXPECT_GT(t.ray(0.5, 2.0, 0.0, -1.0, 1.0), 1.0);
  EXPECT_GT(t.ray(0.5, 2.0, 1.0, 0.0, 4.0), 4.0);
}

TEST(Terrain, ProfileSampledFromTheWavyGroundHasItsHeightsAndRays) {
  const WavyTerrain w{0.3, 5.0};
  auto xs = std::make_shared<std::vector<double>>(), ys = std::make_shared<std::vector<double>>();
  for (int i = 0; i <= 2000; ++i) {
    xs->push_back(-10.0 + 0.01 * i);
    ys->push_back(w.height(xs->back()));
  }
  const ProfileTerrain t{xs, ys};
  // interpolation error a (k dx)^2 / 8 = 0.3 (2 pi 0.01 / 5)^2 / 8 = 6e-6
  for (double x : {-7.3, -1.0, 0.0, 0.4, 1.25, 3.3, 9.0}) EXPECT_NEAR(t.height(x), w.height(x), 6e-6) << x;
  const double ux = std::sin(pi / 6), uy = -std::cos(pi / 6);
  for (double px : {-3.0, -0.7, 0.0, 1.1, 2.9})
    for (double py : {0.5, 1.0, 1.6})
      EXPECT_NEAR(t.ray(px, py, ux, uy, 4.0), w.ray(px, py, ux, uy, 4.0), 2e-5);
}

TEST(Terrain, ProfileSimdRayAndHeightEqualScalarLaneByLane) {
  using B = xsimd::batch<double>;
  constexpr std::size_t W = B::size;
  const ProfileTerrain t = tent();
  alignas(64) double px[W], py[W], out[W], h[W];
  for (std::size_t i = 0; i < W; ++i) {
    px[i] = 0.37 * double(i) - 0.6;
    py[i] = 0.45 + 0.3 * double(i);
  }
  const double ux = std::sin(1.0), uy = -std::cos(1.0);
  t.ray(B::load_aligned(px), B::load_aligned(py), B(ux), B(uy), B(3.0)).store_aligned(out);
  t.height(B::load_aligned(px)).store_aligned(h);
  for (std::size_t i = 0; i < W; ++i) {
    EXPECT_EQ(out[i], t.ray(px[i], py[i], ux, uy, 3.0)) << i;
    EXPECT_EQ(h[i], t.height(px[i])) << i;
  }
}

}  // namespace
}  // namespace podia
