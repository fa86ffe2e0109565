// Order parameter p = min(1, 2 / N_c) on angle sets whose cluster count is known by hand.
#include "analysis/order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace podia::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

TEST(OrderParameter, TwoAntiPhaseClustersGiveOne) {
  const std::vector<double> theta{0.5, 0.51, 0.49, 0.5, 0.52, -0.5, -0.51, -0.49, -0.5, -0.48};
  EXPECT_DOUBLE_EQ(order_parameter(theta), 1.0);
}

TEST(OrderParameter, TenSpreadAnglesGiveOneFifth) {
  std::vector<double> theta;
  for (int n = 0; n < 10; ++n) theta.push_back(-0.45 + 0.1 * n);  // gaps 0.1 > pi/50 = 0.0628
  EXPECT_DOUBLE_EQ(order_parameter(theta), 0.2);
}

TEST(OrderParameter, ThreeClustersGiveTwoThirds) {
  const std::vector<double> theta{-0.6, -0.59, 0.0, 0.01, 0.02, 0.6};
  EXPECT_DOUBLE_EQ(order_parameter(theta), 2.0 / 3.0);
}

TEST(OrderParameter, GapExactlyEpsStaysInTheCluster) {
  // Binary-exact values: gaps of exactly 0.25 join, gaps of 0.75 split -> 3 clusters.
  const std::vector<double> theta{0.0, 0.25, 1.0, 1.25, 2.0};
  EXPECT_DOUBLE_EQ(order_parameter(theta, 0.25), 2.0 / 3.0);
  // A hair smaller eps and the exact gaps split too -> 5 clusters.
  EXPECT_DOUBLE_EQ(order_parameter(theta, 0.2499), 0.4);
}

TEST(OrderParameter, OneFootIsCappedAtOne) {
  const std::vector<double> theta{0.3};
  EXPECT_DOUBLE_EQ(order_parameter(theta), 1.0);  // 2 / 1 capped
}

TEST(OrderParameter, OrderOfInputDoesNotMatter) {
  const std::vector<double> theta{2.0, 0.0, 1.25, 0.25, 1.0};
  EXPECT_DOUBLE_EQ(order_parameter(theta, 0.25), 2.0 / 3.0);
}

TEST(OrderParameter, NaNAnglesAreIgnored) {
  const std::vector<double> theta{nan, 0.0, 1.0, nan, 2.0};
  EXPECT_DOUBLE_EQ(order_parameter(theta), 2.0 / 3.0);
  const std::vector<double> all_nan{nan, nan};
  EXPECT_TRUE(std::isnan(order_parameter(all_nan)));
  EXPECT_TRUE(std::isnan(order_parameter(std::vector<double>{})));
}

TEST(OrderParameter, ScratchOverloadMatchesAndReusesCapacity) {
  std::vector<double> scratch;
  scratch.reserve(16);
  const auto* data = scratch.data();
  const std::vector<double> theta{-0.6, -0.59, 0.0, 0.01, 0.02, 0.6};
  EXPECT_DOUBLE_EQ(order_parameter(theta, scratch), order_parameter(theta));
  EXPECT_EQ(scratch.data(), data);
}

/// The definition read literally: std::sort, then count the gaps above eps.
double reference_p(std::vector<double> th, double eps) {
  std::erase_if(th, [](double v) { return std::isnan(v); });
  if (th.empty()) return std::nan("");
  std::sort(th.begin(), th.end());
  int clusters = 1;
  for (std::size_t i = 1; i < th.size(); ++i) clusters += th[i] - th[i - 1] > eps;
  return std::min(1.0, 2.0 / clusters);
}

TEST(OrderParameter, StridedInPlaceFormMatchesTheDefinition) {
  // The form a GPU thread calls: a strided view (its column), sorting where the angles lie.
  std::mt19937_64 rng(7);
  const double eps = std::numbers::pi / 50;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int N : {1, 2, 3, 10, 65}) {
    for (int trial = 0; trial < 100; ++trial) {
      std::vector<double> th(static_cast<std::size_t>(N));
      for (double& v : th) {
        const int kind = int(rng() % 10);
        v = kind == 0   ? std::nan("")
            : kind == 1 ? 0.25
            : kind == 2 ? 0.25 + eps
                        : u(rng);  // NaNs, ties, gaps of eps
      }
      const double expect = reference_p(th, eps);
      std::vector<double> col(2 * std::size_t(N), 9.0);  // stride 2, as a column of a block of 2
      for (int n = 0; n < N; ++n) col[2 * std::size_t(n)] = th[std::size_t(n)];
      const Strided<double> v{col.data(), 2};
      const double got = order_parameter(Strided<const double>{col.data(), 2}, N, v, eps);
      if (std::isnan(expect)) {
        EXPECT_TRUE(std::isnan(got)) << "N " << N;
      } else {
        EXPECT_EQ(got, expect) << "N " << N << " trial " << trial;
        EXPECT_EQ(order_parameter(th, eps), expect) << "the span form";
      }
      for (int n = 0; n < N; ++n) EXPECT_EQ(col[2 * std::size_t(n) + 1], 9.0) << "wrote outside its column";
    }
  }
}

}  // namespace
}  // namespace podia::analysis
