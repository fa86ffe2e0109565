// podia_cuda_bench: throughput of the CUDA backend (bench/gpu_check.sh runs it on a GPU machine).
//
//   podia_cuda_bench throughput [--t-end T] [--max N]   crawl preset, 1e3 .. N instances
//   podia_cuda_bench sweep PRESET [--set k=v ...]       a whole sweep on the GPU, timed
//
// Flops are counted as BENCHMARKS.md counts them (adds + muls from kernels/foot.hpp, body.hpp,
// events.hpp; divides, square roots and selects not counted): per instance-step N x 344 with no
// event, plus N x 544 per located-event round. Rounds are estimated as 2 per detach (the
// detach-and-reattach, and one push/pull switch per stroke); BENCHMARKS.md counts them instead.
// No FMA in device code, so every counted flop is one instruction.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "cuda/backend.hpp"
#include "ensemble/simulate.hpp"
#include "ensemble/sweep.hpp"
#include "presets/presets.hpp"

namespace {

using namespace podia;

// H100 SXM FP64 peak as the brief gives it (the tensor-core figure). Its FP64 vector units
// give 34 TFLOP/s counting an FMA as 2, i.e. 17 T separate ops/s: the ceiling without FMA.
constexpr double h100_fp64_peak = 67e12;
constexpr double h100_fp64_nofma_ceiling = 17e12;

double flops_per_step(int N) { return 344.0 * N; }
double flops_per_event(int N) { return 544.0 * N; }

int throughput(double t_end, std::int64_t max_n) {
  const auto text = presets::run_preset("crawl");
  RunConfig c =
      resolve_run(parse_toml(std::string(*text) + "\nt_end = " + std::to_string(t_end) + "\n", "crawl"));
  analysis::Windows w = default_windows(t_end);
  w.sample_dt = c.sample_dt;
  w.metric_from = 0.5 * t_end;  // short runs: measure over the second half
  analysis::Rule r;
  const EngineConfig e = engine_config(c, w, r);
  const std::int64_t steps = engine_clock(e).steps;
  std::printf("device: %s\n", cuda::device_description().c_str());
  std::printf(
      "crawl preset, N = %d, t_end = %g (%lld steps of dt = %g), each instance its own random start\n",
      c.model.feet, t_end, (long long)steps, c.dt);
  std::printf("%10s %10s %10s %14s %16s %12s %9s %9s %8s\n", "instances", "wall s", "kernel s", "instances/s",
              "inst-steps/s", "GFLOP/s est", "%of67T", "%of17T", "failed");
  for (std::int64_t n = 1000; n <= max_n; n *= 10) {
    // Inputs are built once, outside the timing of the kernel.
    std::vector<RunInput> inputs(static_cast<std::size_t>(n));
    for (std::int64_t r = 0; r < n; ++r) {
      RunInput& in = inputs[std::size_t(r)];
      in.model = c.model;
      in.initial = initial_state(c, initial_angles(c, std::uint64_t(r)));
      in.refine = 0;
    }
    std::int64_t detaches = 0, failed = 0;
    const auto t0 = std::chrono::steady_clock::now();
    cuda::run_ensemble_cuda(
        e, 0, n, [&](std::int64_t r) { return inputs[std::size_t(r)]; },
        [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
          for (const auto& m : b) {
            detaches += m.steps;
            failed += m.failure != analysis::Failure::none;
          }
        });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const cuda::BlockTiming bt = cuda::last_block_timing();
    // With several blocks only the last one's kernel time is known: scale by runs.
    const double kernel = bt.kernel * double(n) / double(std::max<std::int64_t>(1, bt.runs));
    const double flops = double(n) * double(steps) * flops_per_step(c.model.feet) +
                         2.0 * double(detaches) * flops_per_event(c.model.feet);
    std::printf("%10lld %10.3f %10.3f %14.4g %16.4g %12.1f %8.2f%% %8.2f%% %8lld\n", (long long)n, wall,
                kernel, double(n) / kernel, double(n) * double(steps) / kernel, flops / kernel * 1e-9,
                100.0 * flops / kernel / h100_fp64_peak, 100.0 * flops / kernel / h100_fp64_nofma_ceiling,
                (long long)failed);
    std::fflush(stdout);
  }
  std::printf(
      "flops per step (no event) %.0f, per located-event round %.0f (N = %d; BENCHMARKS.md count); %%of67T: "
      "of the H100 SXM FP64 peak "
      "(67 TFLOP/s, tensor cores); %%of17T: of the non-FMA vector ceiling (34 TFLOP/s FMA = 17 T ops/s)\n",
      flops_per_step(c.model.feet), flops_per_event(c.model.feet), c.model.feet);
  return 0;
}

int sweep(const std::string& preset, const std::vector<std::string>& sets) {
  const SweepSpec s = parse_sweep(sweep_table(preset, "", sets));
  const EngineConfig e = s.engine();
  std::int64_t failed = 0, bounce = 0, crawl = 0;
  const auto t0 = std::chrono::steady_clock::now();
  cuda::run_ensemble_cuda(
      e, 0, s.runs(), [&](std::int64_t r) { return s.make(r); },
      [&](std::int64_t, std::span<const analysis::RunMeasures> b) {
        for (const auto& m : b) {
          failed += m.failure != analysis::Failure::none;
          bounce += m.gait == analysis::Gait::bounce;
          crawl += m.gait == analysis::Gait::crawl;
        }
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const cuda::BlockTiming bt = cuda::last_block_timing();
  std::printf(
      "sweep %s: %lld runs in %.2f s (%.0f runs/s; last block: prepare %.2f s, upload %.3f s, kernel %.2f s, "
      "download %.3f s, finish %.2f s): %lld failed, %lld crawl, %lld bounce\n",
      preset.c_str(), (long long)s.runs(), wall, double(s.runs()) / wall, bt.host_prepare, bt.upload,
      bt.kernel, bt.download, bt.host_finish, (long long)failed, (long long)crawl, (long long)bounce);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string why;
    if (!cuda::cuda_available(&why)) {
      std::fprintf(stderr, "podia_cuda_bench: %s\n", why.c_str());
      return 2;
    }
    const std::string mode = argc > 1 ? argv[1] : "throughput";
    if (mode == "throughput") {
      double t_end = 2.0;
      std::int64_t max_n = 1000000;
      for (int i = 2; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--t-end")) t_end = std::stod(argv[i + 1]);
        if (!std::strcmp(argv[i], "--max")) max_n = std::stoll(argv[i + 1]);
      }
      return throughput(t_end, max_n);
    }
    if (mode == "sweep" && argc > 2) {
      std::vector<std::string> sets;
      for (int i = 3; i + 1 < argc; i += 2)
        if (!std::strcmp(argv[i], "--set")) sets.push_back(argv[i + 1]);
      return sweep(argv[2], sets);
    }
    std::fprintf(stderr,
                 "usage: podia_cuda_bench throughput [--t-end T] [--max N] | sweep PRESET [--set k=v]...\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "podia_cuda_bench: %s\n", e.what());
    return 1;
  }
}
