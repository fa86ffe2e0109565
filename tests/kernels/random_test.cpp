// kernels/random.hpp: counter-based draws, each a pure function of (seed, run, stream, index).
#include "kernels/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace podia {
namespace {

TEST(Random, TheMixerIsSplitMix64) {
  // SplitMix64's first output from state 0 (Steele, Lea, Flood 2014): mix64 adds the golden gamma first
  EXPECT_EQ(random::mix64(0), 0xe220a8397b1dcdafull);
  static_assert(random::mix64(0) == 0xe220a8397b1dcdafull, "constexpr as well");
}

TEST(Random, ADrawDependsOnlyOnItsCounterAndEachStreamIsItsOwn) {
  EXPECT_EQ(random::uniform(7, 3, random::theta_draw, 5), random::uniform(7, 3, random::theta_draw, 5));
  // the streams the runs and the ground use are distinct values, so their draws differ
  std::set<std::uint64_t> streams{random::theta_draw, random::theta_noise, random::fmax_noise,
                                  random::rough_ground};
  EXPECT_EQ(streams.size(), 4u);
  EXPECT_EQ(std::uint64_t(random::rough_ground), 4u);  // a rough ground's heights depend on it
  std::set<double> draws;
  for (std::uint64_t s : streams) draws.insert(random::uniform(7, 3, s, 5));
  EXPECT_EQ(draws.size(), 4u);
}

TEST(Random, UniformLiesInTheUnitIntervalAndNormalIsBoxMuller) {
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = random::uniform(1, 2, random::theta_noise, std::uint64_t(i));
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    const double z = random::normal(1, 2, random::theta_noise, std::uint64_t(i));
    sum += z, sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.05);  // 7 standard errors of the mean
  EXPECT_NEAR(sq / n, 1.0, 0.05);
  // normal draw i is Box-Muller on uniform draws 2i and 2i + 1
  const double u1 = 1.0 - random::uniform(9, 0, random::fmax_noise, 6),
               u2 = random::uniform(9, 0, random::fmax_noise, 7);
  EXPECT_EQ(random::normal(9, 0, random::fmax_noise, 3),
            std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
}

}  // namespace
}  // namespace podia
