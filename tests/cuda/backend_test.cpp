// The CUDA backend on a GPU against the CPU engine. Every test skips, saying why, where no
// usable GPU is present (CI has nvcc but no GPU).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support.hpp"

namespace podia::cuda {
namespace {

using test::same_measures;

TEST(CudaBackend, ThrowsOneLineWithoutGpu) {
  std::string why;
  if (cuda_available(&why)) GTEST_SKIP() << "a GPU is present: nothing to refuse";
  EXPECT_FALSE(why.empty());
  EXPECT_EQ(why.find('\n'), std::string::npos);
  const RunConfig c = test::run_preset("crawl", "t_end = 1.0");
  try {
    run_ensemble_cuda(
        test::engine_of(c), 0, 1, [&](std::int64_t r) { return test::input_of(c, std::uint64_t(r)); },
        [](std::int64_t, std::span<const analysis::RunMeasures>) {});
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find("CUDA"), std::string::npos) << msg;
  }
}

TEST(CudaBackend, WithoutNvccSaysSoAndTheEmulatorStillRuns) {
#if PODIA_HAVE_CUDA_DEVICE
  GTEST_SKIP() << "built with nvcc: the device code is here";
#else
  std::string why;
  EXPECT_FALSE(cuda_available(&why));
  EXPECT_EQ(why.rfind("built without a CUDA compiler", 0), 0u) << why;
  EXPECT_EQ(device_description(), why);
  const RunConfig c = test::run_preset("crawl", "t_end = 2.0");
  const RunInput in = test::input_of(c, 0);
  EXPECT_THROW(simulate_cuda(test::engine_of(c), std::span<const RunInput>(&in, 1), Executor::device),
               std::runtime_error);
  const Trajectories tr =
      simulate_cuda(test::engine_of(c), std::span<const RunInput>(&in, 1), Executor::host);
  EXPECT_EQ(tr.samples[0], tr.capacity);  // t = 0, 0.05, ..., 2: every sample of a stable run
  EXPECT_GT(tr.x[std::size_t(tr.capacity - 1)], tr.x[0]);  // it crawled forward
#endif
}

TEST(CudaBackend, TrajectoriesMatchCpuToT20) {
  PODIA_REQUIRE_GPU();
  for (const char* name :
       {"crawl", "bounce", "walker2", "wavy-fine", "wavy-long", "stairs-wide", "stairs-narrow"}) {
    const RunConfig c = test::run_preset(name, "t_end = 20.0");
    std::vector<RunInput> runs;
    std::vector<SimulateResult> ref;
    for (std::uint64_t r = 0; r < 4; ++r) {
      runs.push_back(test::input_of(c, r));
      ref.push_back(simulate(c, r));
    }
    const Trajectories tr = simulate_cuda(test::engine_of(c), runs, Executor::device);
    double worst = 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      ASSERT_EQ(std::size_t(tr.samples[r]), ref[r].rows()) << name << " run " << r;
      for (std::size_t k = 0; k < ref[r].rows(); ++k) {
        const double* row = ref[r].samples.data() + k * ref[r].columns();
        const std::size_t at = r * std::size_t(tr.capacity) + k;
        const double got[4] = {tr.x[at], tr.y[at], tr.beta[at], tr.W[at]};
        for (int q = 0; q < 4; ++q) {
          const double want = row[1 + q];
          const double err = std::fabs(got[q] - want) / std::max(1.0, std::fabs(want));
          worst = std::max(worst, err);
          ASSERT_LE(err, 1e-9) << name << " run " << r << " sample " << k << " column " << q;
        }
      }
    }
    std::printf("  %-14s worst relative difference to t = 20: %.3g\n", name, worst);
  }
}

TEST(CudaBackend, SweepOf200RunsMatchesCpu) {
  PODIA_REQUIRE_GPU();
  const SweepSpec s =
      test::sweep("phase-mg-fmax", {"sweep.mg={from=0.5,to=3.0,steps=5}",
                                    "sweep.fmax={from=0.2,to=3.2,steps=5}", "sweep.initial_states=8"});
  ASSERT_EQ(s.runs(), 200);
  const auto cpu = test::cpu_measures(s);
  const auto gpu = test::cuda_measures(s, Executor::device);
  ASSERT_EQ(gpu.size(), cpu.size());
  int exact = 0, close = 0, by_gait[3] = {0, 0, 0};
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    EXPECT_EQ(gpu[i].gait, cpu[i].gait) << "run " << i;
    EXPECT_EQ(gpu[i].failure, cpu[i].failure) << "run " << i;
    exact += bool(same_measures(gpu[i], cpu[i], 0));
    const auto c = same_measures(gpu[i], cpu[i], 1e-9);
    close += bool(c);
    EXPECT_TRUE(c) << "run " << i;
    ++by_gait[int(cpu[i].gait)];
  }
  std::printf("  200 runs: %d unstable, %d crawl, %d bounce; %d bit-identical, %d within 1e-9\n", by_gait[0],
              by_gait[1], by_gait[2], exact, close);
}

TEST(CudaBackend, BlocksArriveInRunOrder) {
  PODIA_REQUIRE_GPU();
  const SweepSpec s = test::sweep(
      "phase-mg-fmax",
      {"sweep.mg={from=1.0,to=2.0,steps=3}", "sweep.fmax={from=0.8,to=1.6,steps=3}", "sweep.initial_states=3",
       "model.t_end=20.0", "measure.metric_from=10.0", "measure.metric_to=20.0", "measure.spectrum_from=10.0",
       "measure.spectrum_to=20.0", "measure.stroke_from=10.0", "measure.stroke_to=20.0"});
  const auto whole = test::cuda_measures(s, Executor::device);
  const auto pieces = test::cuda_measures(s, Executor::device, 5);
  const auto host = test::cuda_measures(s, Executor::host);
  ASSERT_EQ(whole.size(), pieces.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_TRUE(same_measures(pieces[i], whole[i], 0))
        << "run " << i << ": a run's result depends on its block";
    EXPECT_TRUE(same_measures(host[i], whole[i], 1e-9)) << "run " << i << ": device vs host emulator";
  }
}

}  // namespace
}  // namespace podia::cuda
