// The GPU's math compiled as host code (cuda/reducer.hpp, cuda/thread_run.hpp, cuda/finish.cpp):
// these tests need no GPU, so CPU-only CI checks what the device runs against analysis:: and
// the CPU engine, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "analysis/order.hpp"
#include "analysis/run_measures.hpp"
#include "cuda/finish.hpp"
#include "cuda/reducer.hpp"
#include "support.hpp"

namespace podia::cuda {
namespace {

using test::same_measures;

TEST(CudaOrderParameter, MatchesAnalysis) {
  std::mt19937_64 rng(7);
  const double eps = std::numbers::pi / 50;
  for (int N : {1, 2, 3, 10, 64, 65, 200}) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> th(static_cast<std::size_t>(N));
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (double& v : th) {
        const int kind = int(rng() % 10);
        v = kind == 0 ? std::nan("") : kind == 1 ? 0.25 : kind == 2 ? 0.25 + eps : u(rng);  // NaNs, ties, gaps of eps
      }
      const double expect = analysis::order_parameter(th, eps);
      std::vector<double> work = th;
      const double got = order_parameter(Strided<double>{work.data(), 1}, N, eps);
      if (std::isnan(expect)) {
        EXPECT_TRUE(std::isnan(got)) << "N " << N;
      } else {
        EXPECT_EQ(got, expect) << "N " << N << " trial " << trial;
      }
    }
  }
  std::vector<double> none = {std::nan(""), std::nan("")};
  EXPECT_TRUE(std::isnan(order_parameter(Strided<double>{none.data(), 1}, 2, eps)));
  // Two anti-phase clusters: p = 1; a strided view (the GPU's layout) reads the same.
  std::vector<double> two = {0.5, 9, -0.5, 9, 0.51, 9, -0.49, 9};
  EXPECT_EQ(order_parameter(Strided<double>{two.data(), 2}, 4, eps), 1.0);
}

/// Feeds one synthetic run to both reducers and compares their verdicts.
void compare_synthetic(std::uint64_t seed, double kernel_fail, double kernel_time, const analysis::Rule& rule) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  analysis::Windows w;
  const int N = 10;
  const double e = seed % 2 ? 1.0 : -1.0;
  analysis::RunAccumulator acc(N, e, w);
  const ReduceConfig rc = reduce_config(w, rule);
  RunReduction r;
  reset(r);
  std::vector<double> spec(std::size_t(rc.spectrum_cap), 0.0), attach(static_cast<std::size_t>(N));
  for (double& a : attach) a = nan_value();
  ReduceObserver obs{&r, {attach.data(), 1}, w.stroke_from, w.stroke_to};
  std::vector<double> theta(static_cast<std::size_t>(N)), work(static_cast<std::size_t>(N));
  const int samples = int(std::llround(100.0 / w.sample_dt));
  const int stop = seed % 3 == 0 ? int(u(rng) * samples) : samples;  // some runs end early
  const double bad_rate = seed % 5 == 0 ? 0.002 : 0.0;
  for (int k = 0; k <= stop; ++k) {
    const double t = k * w.sample_dt;
    const double x = e * 0.3 * t + 0.05 * std::sin(t);
    const double y = 1.2 + 0.1 * std::sin(2.0 * t) + 0.01 * u(rng);
    const double beta = (seed % 7 == 0 ? 0.6 : 0.3) * std::sin(0.1 * t) * u(rng);
    const double W = 0.5 * t;
    const double clr = u(rng) < bad_rate ? -0.01 : 0.2 + u(rng);
    const double xs = u(rng) < bad_rate ? std::nan("") : x;
    for (int n = 0; n < N; ++n) theta[std::size_t(n)] = u(rng) < 0.1 ? 0.5236 : (u(rng) - 0.5) * 2.0;
    // events between samples
    for (int n = 0; n < N; ++n) {
      if (u(rng) < 0.05) {
        const auto kind = u(rng) < 0.5 ? EventKind::attach : EventKind::detach;
        const double te = t - 0.5 * w.sample_dt * u(rng);
        acc.event(te, n, kind);
        obs.on_event(true, n, kind, te);
      }
    }
    acc.sample(t, xs, y, beta, W, theta, clr);
    work = theta;
    sample(r, rc, t, xs, y, beta, W, Strided<double>{work.data(), 1}, N, clr, Strided<double>{spec.data(), 1});
  }
  r.fail = kernel_fail;
  r.fail_time = kernel_time;
  const analysis::RunMeasures expect =
      acc.finish(kernel_failure(kernel_fail), kernel_failure(kernel_fail) == analysis::Failure::none ? std::nan("") : kernel_time, rule);
  const analysis::RunMeasures got =
      finish(r, std::span<const double>(spec.data(), std::size_t(std::min(r.spec_n, rc.spectrum_cap))), e, w, rule);
  EXPECT_TRUE(same_measures(got, expect, 0)) << "seed " << seed;
}

TEST(CudaReducer, MatchesRunAccumulator) {
  analysis::Rule rule;
  for (std::uint64_t seed = 0; seed < 60; ++seed) compare_synthetic(seed, 0, std::nan(""), rule);
  compare_synthetic(3, fail_tilt, 90.0, rule);
  compare_synthetic(4, fail_touch, 10.0, rule);
  compare_synthetic(8, fail_nonfinite, 99.0, rule);
  rule.beta_max = 0.2;  // a stricter backstop than the samples' tilt
  rule.stall_speed = 0.31;
  for (std::uint64_t seed = 100; seed < 110; ++seed) compare_synthetic(seed, 0, std::nan(""), rule);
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
    stable += cpu[i].failure == analysis::Failure::none && std::isfinite(cpu[i].mean_p) && std::isfinite(cpu[i].frequency);
  }
  EXPECT_GT(stable, 0) << "the grid should hold stable runs with every measure";
  EXPECT_LT(stable, int(cpu.size())) << "the grid should hold failures too";
}

TEST(CudaEmulator, TrajectoryMatchesSimulate) {
  for (const char* name : {"crawl", "walker2", "wavy-fine", "stairs-narrow"}) {
    const RunConfig c = test::run_preset(name, "t_end = 20.0");
    const SimulateResult ref = simulate(c, 0);
    const RunInput in = test::input_of(c, 0);
    const Trajectories tr = simulate_cuda(test::engine_of(c), std::span<const RunInput>(&in, 1), Executor::host);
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
