#pragma once
/// Counter-based random numbers: every draw is a pure function of (seed, run, stream, index),
/// so any run, or any subset of a sweep's runs, reproduces alone, in any order, on any rank.
/// The mixer is SplitMix64's finaliser (Steele, Lea, Flood 2014).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace podia::random {

/// Streams: independent families of draws of one run.
enum Stream : std::uint64_t {
  theta_draw = 1,   ///< a run's initial angles (ensemble/simulate.cpp)
  theta_noise = 2,  ///< Monte Carlo noise on the initial angles (ensemble/sweep.cpp)
  fmax_noise = 3,   ///< Monte Carlo noise on the per-foot F_max (ensemble/sweep.cpp)
  rough_ground = 4  ///< the rough ground's wave numbers and phases (config/run_config.cpp)
};

constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

constexpr std::uint64_t bits(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t i) {
  return mix64(mix64(mix64(mix64(seed) ^ run) ^ stream) ^ i);
}

/// Uniform in [0, 1), 53 random bits.
constexpr double uniform(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t i) {
  return double(bits(seed, run, stream, i) >> 11) * 0x1.0p-53;
}

/// Standard normal (Box-Muller on draws 2i and 2i+1).
inline double normal(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t i) {
  const double u1 = 1.0 - uniform(seed, run, stream, 2 * i);  // in (0, 1]
  const double u2 = uniform(seed, run, stream, 2 * i + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace podia::random
