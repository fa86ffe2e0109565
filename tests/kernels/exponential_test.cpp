// kernels/exponential.hpp: phi_0 .. phi_4 against a long-double reference over z in [-100, 0]
// (both branches and the switch at |z| = 1), phi_k(0) = 1/k!, and SIMD lanes equal to the
// scalar path bit for bit.
#include "kernels/exponential.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>
#include <xsimd/xsimd.hpp>

namespace podia {
namespace {

/// phi_k(z), k = 0..4, in long double: the series (60 terms) for |z| <= 4, else e^z and the
/// upward recurrence (each step divides the error by |z| > 4).
void reference(long double z, long double out[5]) {
  const long double fact[5] = {1.0L, 1.0L, 2.0L, 6.0L, 24.0L};
  if (std::fabs(z) <= 4) {
    for (int k = 0; k < 5; ++k) {
      long double term = 1.0L / fact[k], sum = 0;
      for (int j = 0; j < 60; ++j) {
        sum += term;
        term *= z / (long double)(j + k + 1);
      }
      out[k] = sum;
    }
    return;
  }
  out[0] = std::exp(z);
  for (int k = 0; k < 4; ++k) out[k + 1] = (out[k] - 1.0L / fact[k]) / z;
}

std::vector<double> sample_z() {
  std::vector<double> z;
  for (int i = 0; i <= 4000; ++i) z.push_back(-100.0 * i / 4000.0);  // every 0.025
  for (int i = 0; i <= 200; ++i) z.push_back(-1e-3 * i);             // near 0
  for (double d : {1e-12, 1e-9, 1e-6, 1e-3}) {                       // either side of |z| = 1
    z.push_back(-1 + d);
    z.push_back(-1 - d);
  }
  z.push_back(-1.0);
  z.push_back(-1e-300);
  return z;
}

TEST(Exponential, PhisMatchALongDoubleReferenceOverMinus100To0) {
  double worst[5] = {0, 0, 0, 0, 0};
  for (double z : sample_z()) {
    long double ref[5];
    reference(z, ref);
    const Phis<double> p = phis(z);
    const double got[5] = {p.p0, p.p1, p.p2, p.p3, p.p4};
    for (int k = 0; k < 5; ++k) {
      const double rel = double(std::fabs((got[k] - ref[k]) / ref[k]));
      worst[k] = std::max(worst[k], rel);
      EXPECT_LT(rel, 2e-14) << "phi_" << k << "(" << z << ")";
    }
  }
  std::printf("worst relative error phi_0..phi_4: %.2e %.2e %.2e %.2e %.2e\n", worst[0], worst[1], worst[2],
              worst[3], worst[4]);
}

TEST(Exponential, PhisAtZeroAreInverseFactorials) {
  const Phis<double> p = phis(0.0);
  EXPECT_EQ(p.p0, 1.0);
  EXPECT_EQ(p.p1, 1.0);
  EXPECT_EQ(p.p2, 0.5);
  EXPECT_EQ(p.p3, 1.0 / 6.0);
  EXPECT_EQ(p.p4, 1.0 / 24.0);
  // the recurrence phi_k = 1/k! + z phi_{k+1} holds on both branches
  for (double z : {-0.3, -0.999, -1.001, -7.0, -60.0}) {
    const Phis<double> q = phis(z);
    EXPECT_NEAR(q.p0, 1 + z * q.p1, 4e-16 * (1 + std::fabs(z)));
    EXPECT_NEAR(q.p3, 1.0 / 6 + z * q.p4, 4e-16 * (1 + std::fabs(z)));
  }
}

template <class B>
void lanes_equal_scalar() {
  constexpr std::size_t W = B::size;
  const std::vector<double> zs = sample_z();
  for (std::size_t i0 = 0; i0 + W <= zs.size(); i0 += W) {
    alignas(64) double z[W], out[5][W];
    for (std::size_t i = 0; i < W; ++i) z[i] = zs[(i0 + i * 37) % zs.size()];  // lanes mix the branches
    const Phis<B> p = phis(B::load_aligned(z));
    p.p0.store_aligned(out[0]);
    p.p1.store_aligned(out[1]);
    p.p2.store_aligned(out[2]);
    p.p3.store_aligned(out[3]);
    p.p4.store_aligned(out[4]);
    for (std::size_t i = 0; i < W; ++i) {
      const Phis<double> s = phis(z[i]);
      const double want[5] = {s.p0, s.p1, s.p2, s.p3, s.p4};
      for (int k = 0; k < 5; ++k)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(out[k][i]), std::bit_cast<std::uint64_t>(want[k]));
    }
  }
}

TEST(Exponential, SimdLanesEqualTheScalarPathBitForBit) {
  lanes_equal_scalar<xsimd::batch<double, xsimd::sse2>>();
  lanes_equal_scalar<xsimd::batch<double>>();
}

}  // namespace
}  // namespace podia
