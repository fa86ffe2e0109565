// Order parameter p = min(1, 2 / N_c) on angle sets whose cluster count is known by hand.
#include "analysis/order.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace podia::analysis
