// backend/backend.hpp: one factory decides cpu / mpi / cuda; a backend integrates with
// run_ensemble's contract and describes itself for sweep.json.
#include "backend/backend.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "backend/module.hpp"
#include "config/run_config.hpp"
#include "ensemble/sweep.hpp"

namespace {

using namespace podia;

SweepSpec small_sweep() {
  return parse_sweep(sweep_table(
      "", "",
      {"model.preset=\"crawl\"", "model.t_end=2", "sweep.fmax=[0.8,1.2,1.6]", "sweep.initial_states=3"}));
}

TEST(Backend, CpuGivesWhatRunEnsembleGivesInRunOrder) {
  const SweepSpec s = small_sweep();
  const EngineOptions opt{Isa::scalar, Precision::f64, 2, 2};
  const auto make = [&](std::int64_t r) { return s.make(r); };
  std::vector<analysis::RunMeasures> direct, via;
  run_ensemble(s.engine(), opt, 0, s.runs(), make,
               [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
                 direct.insert(direct.end(), b.begin(), b.end());
               });
  const auto b = make_backend("cpu", s.engine(), opt, Distributed{});
  std::int64_t next = 0;
  b->run(0, s.runs(), make, [&](std::int64_t first, std::span<const analysis::RunMeasures> block) {
    EXPECT_EQ(first, next);
    next += std::int64_t(block.size());
    via.insert(via.end(), block.begin(), block.end());
  });
  ASSERT_EQ(via.size(), direct.size());
  ASSERT_EQ(via.size(), 9u);
  for (std::size_t i = 0; i < via.size(); ++i) {
    EXPECT_EQ(via[i].failure, direct[i].failure) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(via[i].x_displacement),
              std::bit_cast<std::uint64_t>(direct[i].x_displacement))
        << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(via[i].mean_p), std::bit_cast<std::uint64_t>(direct[i].mean_p))
        << i;
    EXPECT_EQ(via[i].steps, direct[i].steps) << i;
  }
}

TEST(Backend, DescribeRecordsWhereRunsRanAndRanksOnlyWithSeveral) {
  const SweepSpec s = small_sweep();
  const EngineOptions opt{Isa::scalar, Precision::f32, 3, 5};
  const auto one = make_backend("cpu", s.engine(), opt, Distributed{0, 1})->describe();
  EXPECT_EQ(one["backend"], "cpu");
  EXPECT_EQ(one["isa"], "scalar");
  EXPECT_EQ(one["lanes"], 1);
  EXPECT_EQ(one["threads"], 3);
  EXPECT_EQ(one["chunk"], 5);
  EXPECT_FALSE(one.contains("ranks"));
  EXPECT_EQ(make_backend("cpu", s.engine(), opt, Distributed{0, 4})->describe()["ranks"], 4);
}

TEST(Backend, ABackendThisBuildOrMachineCannotGiveIsBadInput) {
  const SweepSpec s = small_sweep();
  const EngineOptions opt{Isa::scalar, Precision::f64, 1, 8};
  EXPECT_THROW(make_backend("gpu", s.engine(), opt, Distributed{}), ConfigError);
  // auto falls back to the CPU where there is no usable GPU, and never fails
  const auto a = make_backend("auto", s.engine(), opt, Distributed{});
  EXPECT_TRUE(a->describe()["backend"] == "cpu" || a->describe()["backend"] == "cuda");
  // cuda with float, or with several ranks, is refused whatever the machine
  EXPECT_THROW(make_backend("cuda", s.engine(), {Isa::scalar, Precision::f32, 1, 8}, Distributed{}),
               ConfigError);
  // auto with several ranks integrates on the CPUs
  EXPECT_EQ(make_backend("auto", s.engine(), opt, Distributed{0, 2})->describe()["backend"], "cpu");
}

// The CUDA backend is the module libpodia_cuda.so, opened at run time (backend/module.hpp).
// Where it is not installed, cuda fails with one line naming it and auto stays on the CPU.
// (Each test runs in a process of its own: module::open remembers what it found.)
TEST(Backend, WithoutTheCudaModuleCudaSaysSoInOneLineAndAutoRunsOnTheCpu) {
  ::setenv("PODIA_MODULE_DIR", "/nonexistent/podia-modules", 1);
  const SweepSpec s = small_sweep();
  const EngineOptions opt{Isa::scalar, Precision::f64, 1, 8};
  try {
    make_backend("cuda", s.engine(), opt, Distributed{});
    ADD_FAILURE() << "cuda without its module";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("libpodia_cuda.so"), std::string::npos) << m;
    EXPECT_NE(m.find("is not installed"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_EQ(make_backend("auto", s.engine(), opt, Distributed{})->describe()["backend"], "cpu");
  ::unsetenv("PODIA_MODULE_DIR");
}

TEST(Backend, AModuleFromAnotherBuildOrWithoutItsEntryIsRefused) {
  // this build's module folder holds the render module, whose entry is not the CUDA one
  ::setenv("PODIA_MODULE_DIR", PODIA_MODULE_BUILD_DIR, 1);
  std::string why;
  EXPECT_EQ(module::open("libpodia_render.so", "podia_cuda_entry", &why), nullptr);
  EXPECT_NE(why.find("another build"), std::string::npos) << why;
  EXPECT_EQ(module::open("libpodia_nothing.so", "x", &why), nullptr);
  EXPECT_EQ(why, "is not installed");
  EXPECT_NE(module::abi_tag().find("podia-module-1"), std::string::npos);
  ::unsetenv("PODIA_MODULE_DIR");
}

}  // namespace
