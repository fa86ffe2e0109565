// The GPU thread's code (cuda/thread_run.hpp) compiled as host code, the host emulator: these
// tests need no GPU and run in every build, so CPU-only CI checks what the device runs against
// the CPU engine, bit for bit. The two share their driver, sampler and reducer; what these
// catch is a drift in how each backend wires them (clock, packing, windows, rule, failure).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/run_measures.hpp"
#include "support.hpp"

namespace podia::cuda {
namespace {

using test::same_measures;

/// The CPU engine's measures of `runs` (one thread, chunks of `chunk`) and the emulator's.
void expect_emulator_matches_cpu(const EngineConfig& cfg, const std::vector<RunInput>& runs, Isa isa,
                                 int chunk, const char* what) {
  EngineOptions opt;
  opt.isa = isa;
  opt.chunk = chunk;
  std::vector<analysis::RunMeasures> cpu, emu;
  const auto make = [&](std::int64_t r) { return runs[std::size_t(r)]; };
  run_ensemble(cfg, opt, 0, std::int64_t(runs.size()), make,
               [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
                 cpu.insert(cpu.end(), b.begin(), b.end());
               });
  run_ensemble_on(
      Executor::host, cfg, 0, std::int64_t(runs.size()), make,
      [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
        emu.insert(emu.end(), b.begin(), b.end());
      },
      3);
  ASSERT_EQ(cpu.size(), runs.size()) << what;
  ASSERT_EQ(emu.size(), runs.size()) << what;
  for (std::size_t i = 0; i < runs.size(); ++i)
    EXPECT_TRUE(same_measures(emu[i], cpu[i], 0)) << what << " run " << i;
}

TEST(CudaEmulator, MatchesCpuEngineOnEveryTerrainAndIsa) {
  // wavy and stairs terrain, lane vectors of every width against one thread's double
  for (const char* name : {"crawl", "wavy-fine", "stairs-narrow"}) {
    const RunConfig c = test::run_preset(name, "t_end = 12.0");
    std::vector<RunInput> runs;
    for (std::uint64_t r = 0; r < 5; ++r) runs.push_back(test::input_of(c, r));
    for (Isa isa : {Isa::scalar, best_isa()})
      expect_emulator_matches_cpu(test::engine_of(c), runs, isa, 2, name);
  }
}

TEST(CudaEmulator, MatchesCpuEngineWithDenseSamples) {
  // dt = 0.02, sample_dt = 0.03, t_end = 12.01: dense samples and a shorter last step on the
  // device's W = 1 path, against lane vectors (the light star refines its steps)
  for (const char* extra : {"t_end = 12.01\ndt = 0.02\nsample_dt = 0.03",
                            "t_end = 12.01\ndt = 0.02\nsample_dt = 0.03\nmg = 0.5"}) {
    const RunConfig c = test::run_preset("crawl", extra);
    const EngineConfig cfg = test::engine_of(c);
    ASSERT_EQ(engine_clock(cfg).sample_every, 0);
    ASSERT_FALSE(engine_clock(cfg).whole_end);
    std::vector<RunInput> runs;
    for (std::uint64_t r = 0; r < 5; ++r) runs.push_back(test::input_of(c, r));
    for (Isa isa : {Isa::scalar, best_isa()}) expect_emulator_matches_cpu(cfg, runs, isa, 2, extra);
  }
}

TEST(CudaEmulator, HonoursTheRulesTiltBackstop) {
  // A sample backstop stricter than the integrator's own tilt check: both backends must pass
  // rule.beta_max to their reducer (the CPU's RunAccumulator, the device's ReduceConfig).
  const RunConfig c = test::run_preset("bounce", "t_end = 12.0");
  EngineConfig cfg = test::engine_of(c);
  std::vector<RunInput> runs;
  for (std::uint64_t r = 0; r < 4; ++r) runs.push_back(test::input_of(c, r));
  EngineOptions opt;
  std::vector<analysis::RunMeasures> loose;
  run_ensemble(
      cfg, opt, 0, 4, [&](std::int64_t r) { return runs[std::size_t(r)]; },
      [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
        loose.insert(loose.end(), b.begin(), b.end());
      });
  double beta = 0;
  for (const auto& m : loose) beta = std::max(beta, m.max_abs_beta);
  ASSERT_GT(beta, 0.0);
  cfg.rule.beta_max = 0.5 * beta;  // some run now tilts by the samples' clause (d)
  expect_emulator_matches_cpu(cfg, runs, Isa::scalar, 4, "beta_max / 2");
  std::vector<analysis::RunMeasures> strict;
  run_ensemble(
      cfg, opt, 0, 4, [&](std::int64_t r) { return runs[std::size_t(r)]; },
      [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
        strict.insert(strict.end(), b.begin(), b.end());
      });
  int tilted = 0;
  for (const auto& m : strict) tilted += m.failure == analysis::Failure::tilt;
  EXPECT_GT(tilted, 0) << "the stricter backstop should fail a run by tilt";
}

/// A small grid over the phase plane, short enough for CPU CI (windows scaled to t_end = 30).
SweepSpec small_sweep(int mg_steps, int fmax_steps, int states) {
  return test::sweep("phase-mg-fmax",
                     {"sweep.mg={from=0.5,to=3.0,steps=" + std::to_string(mg_steps) + "}",
                      "sweep.fmax={from=0.4,to=2.8,steps=" + std::to_string(fmax_steps) + "}",
                      "sweep.initial_states=" + std::to_string(states), "model.t_end=30.0",
                      "measure.metric_from=20.0", "measure.metric_to=30.0", "measure.spectrum_from=10.0",
                      "measure.spectrum_to=30.0", "measure.stroke_from=10.0", "measure.stroke_to=30.0"});
}

TEST(CudaEmulator, MatchesCpuEngineBitForBit) {
  const SweepSpec s = small_sweep(3, 4, 2);  // 24 runs: light (refined dt), crawls, bounces, failures
  const auto cpu = test::cpu_measures(s, Isa::scalar);
  const auto emu = test::cuda_measures(s, Executor::host, 7);  // blocks of 7: block edges too
  ASSERT_EQ(cpu.size(), emu.size());
  int stable = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    EXPECT_TRUE(same_measures(emu[i], cpu[i], 0)) << "run " << i;
    stable += cpu[i].failure == analysis::Failure::none && std::isfinite(cpu[i].mean_p) &&
              std::isfinite(cpu[i].frequency);
  }
  EXPECT_GT(stable, 0) << "the grid should hold stable runs with every measure";
  EXPECT_LT(stable, int(cpu.size())) << "the grid should hold failures too";
}

TEST(CudaEmulator, TrajectoryMatchesSimulate) {
  for (const char* name : {"crawl", "walker2", "wavy-fine", "stairs-narrow"}) {
    const RunConfig c = test::run_preset(name, "t_end = 20.0");
    const SimulateResult ref = simulate(c, 0);
    const RunInput in = test::input_of(c, 0);
    const Trajectories tr =
        simulate_cuda(test::engine_of(c), std::span<const RunInput>(&in, 1), Executor::host);
    ASSERT_EQ(std::size_t(tr.samples[0]), ref.rows()) << name;
    for (std::size_t k = 0; k < ref.rows(); ++k) {
      const double* row = ref.samples.data() + k * ref.columns();
      ASSERT_EQ(tr.x[k], row[1]) << name << " sample " << k;
      ASSERT_EQ(tr.y[k], row[2]) << name << " sample " << k;
      ASSERT_EQ(tr.beta[k], row[3]) << name << " sample " << k;
      ASSERT_EQ(tr.W[k], row[4]) << name << " sample " << k;
    }
    EXPECT_EQ(tr.final[0].gx, ref.final.gx) << name;
    EXPECT_EQ(tr.final[0].mode, ref.final.mode) << name;
    EXPECT_EQ(tr.final[0].att, ref.final.att) << name;
  }
}

}  // namespace
}  // namespace podia::cuda
