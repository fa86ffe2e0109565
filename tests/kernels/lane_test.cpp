// kernels/lane.hpp and kernels/trig.hpp: the primitives every lane type must compute alike.
#include "kernels/lane.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "kernels/trig.hpp"

namespace podia {
namespace {

// Calls check(std::type_identity<T>{}) for every lane type these tests compile: the two
// scalars, SSE2 batches and the build's default batches.
template <class F>
void on_every_lane_type(F&& check) {
  check(std::type_identity<double>{});
  check(std::type_identity<float>{});
  check(std::type_identity<xsimd::batch<double, xsimd::sse2>>{});
  check(std::type_identity<xsimd::batch<float, xsimd::sse2>>{});
  check(std::type_identity<xsimd::batch<double>>{});
  check(std::type_identity<xsimd::batch<float>>{});
}

// The lanes of v, in order (a scalar is one lane).
template <class T>
std::vector<lane::scalar_t<T>> lanes_of(const T& v) {
  alignas(64) lane::scalar_t<T> out[lane::width<T>];
  if constexpr (lane::width<T> == 1) {
    out[0] = v;
  } else {
    v.store_aligned(out);
  }
  return {out, out + lane::width<T>};
}

// a b + c where the product's low bits decide the answer: (1 + u)(1 - u) - 1 = -u^2 exactly,
// while a rounded product is 1 and gives 0. Fused on every lane type, or the lanes would
// differ from the scalar path.
template <class T>
void expect_fused() {
  using S = lane::scalar_t<T>;
  const S u = std::is_same_v<S, double> ? std::ldexp(1.0, -30) : std::ldexp(1.0f, -13);
  const std::vector<S> out = lanes_of(lane::fma(T(S(1) + u), T(S(1) - u), T(S(-1))));
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k], -u * u) << "lane " << k;
}

TEST(LaneFma, RoundsOnceOnEveryLaneType) {
  on_every_lane_type([](auto t) { expect_fused<typename decltype(t)::type>(); });
}

// fnma = c - a b and fms = a b - c, each rounded once, with the scalar path's exact negation:
// (1 + u)(1 - u) = 1 - u^2 exactly, so 1 - that is u^2 and that - 1 is -u^2 only when fused;
// and -(+0 * 1) + -0 = -0, (-0 * 1) - +0 = -0 (a negation written as 0 - x gives +0 in both).
template <class T>
void expect_signed_fused() {
  using S = lane::scalar_t<T>;
  const S u = std::is_same_v<S, double> ? std::ldexp(1.0, -30) : std::ldexp(1.0f, -13);
  for (S v : lanes_of(lane::fnma(T(S(1) + u), T(S(1) - u), T(S(1))))) EXPECT_EQ(v, u * u);
  for (S v : lanes_of(lane::fms(T(S(1) + u), T(S(1) - u), T(S(1))))) EXPECT_EQ(v, -u * u);
  for (S v : lanes_of(lane::fnma(T(S(0)), T(S(1)), T(-S(0)))))
    EXPECT_TRUE(std::signbit(v)) << "fnma(+0, 1, -0)";
  for (S v : lanes_of(lane::fms(T(-S(0)), T(S(1)), T(S(0)))))
    EXPECT_TRUE(std::signbit(v)) << "fms(-0, 1, +0)";
}

TEST(LaneFma, NegatedFormsRoundOnceAndKeepTheSignOfZero) {
  on_every_lane_type([](auto t) { expect_signed_fused<typename decltype(t)::type>(); });
}

#if defined(PODIA_TEST_AVX512)
}  // namespace
namespace test {
unsigned avx512_lane_failures_double();  // lane_avx512.cpp: bit k set = check k failed
unsigned avx512_lane_failures_float();
}  // namespace test
namespace {

TEST(LaneFma, Avx512BatchesRoundOnceAndKeepTheSignOfZero) {
  if (!xsimd::available_architectures().avx512bw) GTEST_SKIP() << "this CPU has no avx512bw";
  EXPECT_EQ(test::avx512_lane_failures_double(), 0u);
  EXPECT_EQ(test::avx512_lane_failures_float(), 0u);
}
#endif

TEST(LaneFma, MatchesStdFmaOnOrdinaryValues) {
  using B = xsimd::batch<double>;
  alignas(64) double a[B::size], b[B::size], c[B::size], out[B::size];
  for (std::size_t k = 0; k < B::size; ++k) {
    a[k] = 0.1 * double(k + 1) + 1e-3;
    b[k] = -3.7 + double(k);
    c[k] = 1.0 / 3.0;
  }
  lane::fma(B::load_aligned(a), B::load_aligned(b), B::load_aligned(c)).store_aligned(out);
  for (std::size_t k = 0; k < B::size; ++k) EXPECT_EQ(out[k], std::fma(a[k], b[k], c[k]));
}

// lane::bits: lane k of a mask is bit k, whatever the lane type (the driver's bookkeeping
// visits lanes by these bits, so a wrong order would hand runs to the wrong lanes).
template <class T>
void expect_bits() {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  for (unsigned pattern : {0u, 1u, 0x5u, 0xAu, 0x9u, 0xFFFFu}) {
    alignas(64) S v[W];
    unsigned want = 0;
    for (std::size_t k = 0; k < W; ++k) {
      const bool on = (pattern >> k) & 1u;
      v[k] = on ? S(1) : S(-1);
      want |= unsigned(on) << k;
    }
    T x;
    if constexpr (W == 1) {
      x = v[0];
    } else {
      x = T::load_aligned(v);
    }
    EXPECT_EQ(lane::bits(x > T(0)), want) << "pattern " << pattern << ", width " << W;
  }
}

TEST(LaneBits, LaneKIsBitKOnEveryLaneType) {
  on_every_lane_type([](auto t) { expect_bits<typename decltype(t)::type>(); });
}

// lane::from_bits inverts lane::bits for every pattern of the width, and ignores the bits
// above it (the driver passes sets of lanes as bits).
template <class T>
unsigned from_bits_failures() {
  constexpr unsigned W = unsigned(lane::width<T>);
  unsigned bad = 0;
  for (unsigned pattern = 0; pattern < (1u << W); ++pattern) {
    if (lane::bits(lane::from_bits<T>(pattern)) != pattern) ++bad;
    if (lane::bits(lane::from_bits<T>(pattern | (0xA5u << W))) != pattern) ++bad;
  }
  return bad;
}

TEST(LaneBits, FromBitsInvertsBitsOnEveryLaneType) {
  on_every_lane_type([](auto t) {
    using T = typename decltype(t)::type;
    EXPECT_EQ(from_bits_failures<T>(), 0u) << "width " << lane::width<T>;
  });
}

// lane::min / max are a < b ? a : b and a > b ? a : b on every lane type, NaN and signed
// zeros included (x86 batches use minpd / maxpd, whose operand order gives exactly that).
template <class T>
void expect_min_max_as_select() {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S vals[] = {S(-1.5), S(2), S(0), S(-0.0), nan, S(1e30)};
  for (S x : vals)
    for (S y : vals) {
      alignas(64) S lo[W], hi[W];
      if constexpr (W == 1) {
        lo[0] = lane::min(x, y);
        hi[0] = lane::max(x, y);
      } else {
        lane::min(T(x), T(y)).store_aligned(lo);
        lane::max(T(x), T(y)).store_aligned(hi);
      }
      const S want_lo = x < y ? x : y, want_hi = x > y ? x : y;
      for (std::size_t k = 0; k < W; ++k) {
        EXPECT_EQ(std::memcmp(&lo[k], &want_lo, sizeof(S)), 0) << "min(" << x << ", " << y << ")";
        EXPECT_EQ(std::memcmp(&hi[k], &want_hi, sizeof(S)), 0) << "max(" << x << ", " << y << ")";
      }
    }
}

TEST(LaneMinMax, SameBitsAsTheSelectOnEveryLaneType) {
  on_every_lane_type([](auto t) { expect_min_max_as_select<typename decltype(t)::type>(); });
}

// sincos skips its reduction when every lane has |x| < pi/4: a lane must get the same bits
// whether its neighbours took that path or not.
TEST(Sincos, FirstOctantPathGivesTheFullPathsBits) {
  using B = xsimd::batch<double>;
  static_assert(B::size >= 2);
  alignas(64) double inside[B::size], mixed[B::size];
  for (std::size_t k = 0; k < B::size; ++k) inside[k] = mixed[k] = -0.7 + 0.37 * double(k) / double(B::size);
  mixed[B::size - 1] = 2.5;  // one lane outside: the whole batch takes the reduction
  B s1, c1, s2, c2;
  sincos(B::load_aligned(inside), s1, c1);
  sincos(B::load_aligned(mixed), s2, c2);
  alignas(64) double a[B::size], b[B::size], d[B::size], e[B::size];
  s1.store_aligned(a);
  s2.store_aligned(b);
  c1.store_aligned(d);
  c2.store_aligned(e);
  for (std::size_t k = 0; k + 1 < B::size; ++k) {
    EXPECT_EQ(a[k], b[k]) << "sin, lane " << k;
    EXPECT_EQ(d[k], e[k]) << "cos, lane " << k;
    double s, c;
    sincos(inside[k], s, c);  // the scalar path, alone in its octant
    EXPECT_EQ(a[k], s);
    EXPECT_EQ(d[k], c);
    EXPECT_NEAR(s, std::sin(inside[k]), 2e-16);
    EXPECT_NEAR(c, std::cos(inside[k]), 2e-16);
  }
  EXPECT_NEAR(b[B::size - 1], std::sin(2.5), 4e-16);
  EXPECT_NEAR(e[B::size - 1], std::cos(2.5), 4e-16);
}

}  // namespace
}  // namespace podia
