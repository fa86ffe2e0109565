#pragma once
// Shared helpers of the CUDA backend's tests: scenarios from the presets, the CPU reference,
// and field-by-field comparison of run measures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "analysis/run_measures.hpp"
#include "config/run_config.hpp"
#include "cuda/backend.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/simulate.hpp"
#include "ensemble/sweep.hpp"
#include "presets/presets.hpp"

namespace podia::cuda::test {

/// Skips the calling test with the reason when no GPU is usable.
#define PODIA_REQUIRE_GPU()                                                        \
  do {                                                                             \
    std::string why_;                                                              \
    if (!::podia::cuda::cuda_available(&why_)) GTEST_SKIP() << "no GPU: " << why_; \
  } while (0)

/// A run preset resolved, with the keys of `extra` (TOML, e.g. "t_end = 20.0") overriding it.
inline RunConfig run_preset(const std::string& name, const std::string& extra = "") {
  const auto text = presets::run_preset(name);
  EXPECT_TRUE(text) << name;
  toml::table t = parse_toml(*text, name);
  merge_into(t, parse_toml(extra, "extra"));
  return resolve_run(t);
}

/// The EngineConfig of a single-run config (windows scaled into [0, t_end]).
inline EngineConfig engine_of(const RunConfig& c) {
  analysis::Windows w = default_windows(c.t_end);
  w.sample_dt = c.sample_dt;
  analysis::Rule r;
  return engine_config(c, w, r);
}

inline RunInput input_of(const RunConfig& c, std::uint64_t run) {
  RunInput in;
  in.model = c.model;
  in.initial = initial_state(c, initial_angles(c, run));
  in.refine = stiffness_refinement(c);
  return in;
}

/// A sweep preset with `--set`s.
inline SweepSpec sweep(const std::string& preset, const std::vector<std::string>& sets) {
  return parse_sweep(sweep_table(preset, "", sets));
}

/// The CPU engine's measures of every run of a sweep (widest ISA, every core).
inline std::vector<analysis::RunMeasures> cpu_measures(const SweepSpec& s, Isa isa = best_isa()) {
  EngineOptions opt;
  opt.isa = isa;
  opt.threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<analysis::RunMeasures> out;
  run_ensemble(
      s.engine(), opt, 0, s.runs(), [&](std::int64_t r) { return s.make(r); },
      [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
        out.insert(out.end(), b.begin(), b.end());
      });
  return out;
}

/// Measures of every run of a sweep on the CUDA backend's executor.
inline std::vector<analysis::RunMeasures> cuda_measures(const SweepSpec& s, Executor ex,
                                                        std::int64_t max_block = 0) {
  std::vector<analysis::RunMeasures> out;
  run_ensemble_on(
      ex, s.engine(), 0, s.runs(), [&](std::int64_t r) { return s.make(r); },
      [&](std::int64_t first, std::span<const analysis::RunMeasures> b) {
        EXPECT_EQ(first, std::int64_t(out.size())) << "blocks arrive in run order";
        out.insert(out.end(), b.begin(), b.end());
      },
      max_block);
  return out;
}

/// a and b agree to `rel` relative (both NaN counts as agreement; rel = 0: bit for bit).
inline bool close(double a, double b, double rel) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (rel == 0) return a == b;
  return std::fabs(a - b) <= rel * std::max({std::fabs(a), std::fabs(b), 1e-300}) ||
         std::fabs(a - b) <= 1e-15;
}

inline bool close(int a, int b, double) { return a == b; }
inline bool close(analysis::Failure a, analysis::Failure b, double) { return a == b; }
inline bool close(analysis::Gait a, analysis::Gait b, double) { return a == b; }
inline std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
inline std::string shown(int v) { return std::to_string(v); }
inline std::string shown(analysis::Failure f) { return std::string(to_string(f)); }
inline std::string shown(analysis::Gait g) { return std::string(to_string(g)); }

/// Every field of two run measures agrees (names the first that does not). Driven by
/// PODIA_RUN_MEASURES: a measure added there is compared here too.
inline ::testing::AssertionResult same_measures(const analysis::RunMeasures& a,
                                                const analysis::RunMeasures& b, double rel) {
#define PODIA_X(type, name, init, meaning) \
  if (!close(a.name, b.name, rel))         \
    return ::testing::AssertionFailure() << #name " " << shown(a.name) << " vs " << shown(b.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return ::testing::AssertionSuccess();
}

}  // namespace podia::cuda::test
