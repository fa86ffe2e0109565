// podia_bench: the kernel per instruction set, the Odeint peer, the FMA peak and a sweep end
// to end (BENCHMARKS.md). main() checks the peer against podia first, then registers only the
// benchmarks this CPU can run (xsimd::available_architectures), so the binary starts on AVX2.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <xsimd/xsimd.hpp>

#include "bench/bench_common.hpp"
#include "bench/odeint_peer.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/simulate.hpp"
#include "ensemble/sweep.hpp"

namespace podia::bench {
void register_kernel_scalar();
void register_kernel_sse2();
#if PODIA_BENCH_X86
void register_kernel_avx2();
void register_kernel_avx512();
void register_fma_avx2();
void register_fma_avx512();
#endif

namespace {

struct NoEvents {
  void operator()(double, int, EventKind) const {}
};

/// BM_Odeint/N: the peer stepping one instance at a time, dt = 1e-2, from the same warm states.
void BM_Odeint(benchmark::State& st) {
  const int N = int(st.range(0));
  const RunConfig c = crawl_config(N);
  const auto& warm = warm_states(N);
  std::size_t k = 0;
  OdeintPeer peer(c.model, warm[k]);
  long restarts = 0;
  for (auto _ : st) {
    for (int i = 0; i < 20; ++i) peer.step(kDt, NoEvents{});
    if (!peer.alive() || peer.t() > kWarmTo - 0.5 * kDt) {
      st.PauseTiming();
      k = (k + 1) % warm.size();
      peer = OdeintPeer(c.model, warm[k]);
      ++restarts;
      st.ResumeTiming();
    }
  }
  st.counters["inst_steps/s"] = benchmark::Counter(double(st.iterations()) * 20, benchmark::Counter::kIsRate);
  st.counters["restarts"] = double(restarts);
}

/// BM_SweepEndToEnd/threads/precision: run_ensemble over the phase-mg-fmax preset as
/// `podia sweep --preset phase-mg-fmax` runs it (176 cells x 8 initial states = 1408 runs, N = 10,
/// t = 100), best instruction set, the command's chunk of 64 runs (22 chunks). Until Dec 16 it ran
/// 176 runs in chunks of 16: 11 chunks, which two threads split 6 / 5, so 2 threads could not
/// read more than 11/6 = 1.83x of one.
void BM_SweepEndToEnd(benchmark::State& st) {
  const SweepSpec spec = parse_sweep(sweep_table("phase-mg-fmax", "", {}));
  const EngineConfig cfg = spec.engine();
  EngineOptions opt;
  opt.isa = best_isa();
  opt.precision = st.range(1) ? Precision::f32 : Precision::f64;
  opt.threads = int(st.range(0));
  opt.chunk = EngineOptions{}.chunk;  // podia sweep's default
  long stable = 0;
  timespec c0, c1;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  for (auto _ : st) {
    stable = 0;
    run_ensemble(
        cfg, opt, 0, spec.runs(), [&](std::int64_t r) { return spec.make(r); },
        [&](std::int64_t, std::span<const analysis::RunMeasures> m) {
          for (const auto& x : m) stable += x.failure == analysis::Failure::none;
        });
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  const double cpu = double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec);
  // runs per CPU second of all threads: equal at 1 and 2 threads means perfect scaling on idle cores
  st.counters["runs/cpu_s"] = double(st.iterations()) * double(spec.runs()) / cpu;
  st.SetLabel(to_string(opt.isa) + (st.range(1) ? " f32" : " f64"));
  st.counters["runs/s"] =
      benchmark::Counter(double(st.iterations()) * double(spec.runs()), benchmark::Counter::kIsRate);
  st.counters["runs"] = double(spec.runs());
  st.counters["stable"] = double(stable);
}

/// The peer against podia: crawl preset, x(t = 20), dt = 1e-3. podia step-end runs the same
/// first-order scheme and should agree to rounding; podia located is the accurate answer.
void validate_peer() {
  RunConfig c = crawl_config(10);
  c.dt = 1e-3;
  c.t_end = 20;
  c.sample_dt = 1;
  c.stiffness = StiffnessPolicy::off;
  const Instance init = initial_state(c, initial_angles(c, 0));
  OdeintPeer peer(c.model, init);
  for (int i = 0; i < 20000; ++i) peer.step(c.dt, NoEvents{});
  std::printf("peer check (crawl, dt = 1e-3, t = 20):\n");
  std::printf("  odeint peer (step-end)   x = %.6f  y = %.6f%s\n", peer.state()[0], peer.state()[1],
              peer.alive() ? "" : "  FAILED");
  for (bool locate : {false, true}) {
    c.events = locate ? EventsMode::located : EventsMode::step_end;
    const SimulateResult r = simulate(c, 0);
    std::printf("  podia %-18s x = %.6f  y = %.6f%s   |dx| vs peer = %.2e\n", locate ? "located" : "step-end",
                r.final.body.x, r.final.body.y, r.final.alive > 0.5 ? "" : "  FAILED",
                std::abs(r.final.body.x - peer.state()[0]));
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace podia::bench

int main(int argc, char** argv) {
  using namespace podia::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  validate_peer();
  const auto have = xsimd::available_architectures();
  std::printf("CPU: sse2 %d  avx2 %d  fma3 %d  avx512bw %d\n", int(have.sse2), int(have.avx2),
              int(have.fma3_avx2), int(have.avx512bw));
  for (int N : {2, 10, 100, 1000}) warm_states(N);  // once, before any timing
  register_kernel_scalar();
  register_kernel_sse2();
#if PODIA_BENCH_X86
  if (have.avx2 && have.fma3_avx2) {
    register_kernel_avx2();
    register_fma_avx2();
  }
  if (have.avx512bw) {
    register_kernel_avx512();
    register_fma_avx512();
  } else {
    std::printf("AVX-512 benchmarks skipped: this CPU has no avx512bw\n");
  }
#endif
  benchmark::RegisterBenchmark("BM_Odeint", BM_Odeint)
      ->Arg(2)
      ->Arg(10)
      ->Arg(100)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_SweepEndToEnd", BM_SweepEndToEnd)
      ->Args({1, 0})
      ->Args({2, 0})
      ->Args({1, 1})
      ->Args({2, 1})
      ->ArgNames({"threads", "f32"})
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
