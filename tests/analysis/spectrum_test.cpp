// Vertical spectrum of sampled sines (known frequency and amplitude) and of white noise.
#include "analysis/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace podia::analysis {
namespace {

constexpr double dt = 0.05;

/// y over t in [50, 100] sampled every dt (1001 samples, like the default spectrum window).
std::vector<double> sine(double f, double A, double offset = 1.0, double phase = 0.3) {
  std::vector<double> y;
  for (int i = 0; i <= 1000; ++i) {
    const double t = 50 + i * dt;
    y.push_back(offset + A * std::sin(2 * std::numbers::pi * f * t + phase));
  }
  return y;
}

TEST(VerticalSpectrum, SineOnABin) {
  const double f = 0.3, A = 0.2;  // 0.3 * 1001 * 0.05 = 15.015 bins: nearly on bin 15
  const Spectrum s = vertical_spectrum(sine(f, A), dt);
  EXPECT_NEAR(s.frequency, f, 0.01 * f);
  EXPECT_GT(s.peak_share, 0.9);
  EXPECT_NEAR(s.y_std, A / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(s.band_amplitude, A, 0.03 * A);
}

TEST(VerticalSpectrum, SinesBetweenBinsAreRefinedWithinOnePercent) {
  // n dt = 50.05: these frequencies sit 0.1 .. 0.5 bin off the nearest bin.
  for (double f : {0.211, 0.33, 0.47, 0.6, 0.8, 1.13}) {
    SCOPED_TRACE(f);
    const Spectrum s = vertical_spectrum(sine(f, 0.5), dt);
    EXPECT_NEAR(s.frequency, f, 0.01 * f);
    EXPECT_GT(s.peak_share, 0.8);  // rectangular window: >= 85% within +-1 bin
    EXPECT_NEAR(s.y_std, 0.5 / std::sqrt(2.0), 2e-3);
    EXPECT_NEAR(s.band_amplitude, 0.5, 0.1 * 0.5);
  }
}

TEST(VerticalSpectrum, WhiteNoiseHasLowPeakShare) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> y(1001);
  for (double& v : y) v = 3.0 + normal(rng);
  const Spectrum s = vertical_spectrum(y, dt);
  EXPECT_LT(s.peak_share, 0.1);  // ~500 bins share the power
  double mean = 0, var = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  for (double v : y) var += (v - mean) * (v - mean);
  EXPECT_NEAR(s.y_std, std::sqrt(var / static_cast<double>(y.size())), 1e-12);
}

TEST(VerticalSpectrum, OddAndEvenLengthsAgree) {
  auto y = sine(0.4, 1.0);
  y.pop_back();  // 1000 samples, even length with a Nyquist bin
  const Spectrum s = vertical_spectrum(y, dt);
  EXPECT_NEAR(s.frequency, 0.4, 0.004);
  EXPECT_GT(s.peak_share, 0.9);
}

TEST(VerticalSpectrum, TooFewSamplesGiveNaN) {
  const std::vector<double> y{1.0, 2.0, 1.0};
  const Spectrum s = vertical_spectrum(y, dt);
  EXPECT_TRUE(std::isnan(s.frequency));
  EXPECT_TRUE(std::isnan(s.peak_share));
  EXPECT_TRUE(std::isnan(s.y_std));
  EXPECT_TRUE(std::isnan(s.band_amplitude));
}

TEST(VerticalSpectrum, ConstantSignalHasNoPeak) {
  const std::vector<double> y(100, 1.5);
  const Spectrum s = vertical_spectrum(y, dt);
  EXPECT_DOUBLE_EQ(s.y_std, 0.0);
  EXPECT_TRUE(std::isnan(s.frequency));
  EXPECT_TRUE(std::isnan(s.peak_share));
}

}  // namespace
}  // namespace podia::analysis
