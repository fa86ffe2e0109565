#pragma once
/// BM_FmaPeak<double|float, isa>: the machine's fused multiply-add peak on one core, the
/// ceiling the kernel's flop rate is compared against (and, double, on both cores at once:
/// BM_FmaPeak<double, isa>/real_time/threads:2, the ceiling of 2-thread scaling). kChains independent
/// accumulators (more than FMA latency x FMA ports per cycle: 4 cycles x 2 ports = 8 on current x86 cores)
/// each run acc = fma(acc, a, b); every FMA lane is 2 flops.
///
/// xsimd 8.1 has a fused kernel only for the fma3 architectures; on avx512 its fma is the
/// generic x * y + z, so the probe files are compiled with -ffp-contract=fast (the rest of
/// podia keeps contract=off) and the disassembly is checked for vfmadd (BENCHMARKS.md).
#include <benchmark/benchmark.h>

#include <string>
#include <xsimd/xsimd.hpp>

namespace podia::bench {

inline constexpr int kChains = 12;
inline constexpr int kFmaRepeat = 1000;

template <class B>
void BM_FmaPeak(benchmark::State& st) {
  using S = typename B::value_type;
  B a(S(0.999999)), c(S(1e-6));
  benchmark::DoNotOptimize(a);
  benchmark::DoNotOptimize(c);
  B acc[kChains];
  for (int k = 0; k < kChains; ++k) acc[k] = B(S(k));
  for (auto _ : st) {
    for (int r = 0; r < kFmaRepeat; ++r) {
#pragma GCC unroll 12
      for (int k = 0; k < kChains; ++k) acc[k] = xsimd::fma(acc[k], a, c);
    }
    for (int k = 0; k < kChains; ++k) benchmark::DoNotOptimize(acc[k]);
  }
  st.counters["flop/s"] = benchmark::Counter(double(st.iterations()) * kFmaRepeat * kChains * B::size * 2.0,
                                             benchmark::Counter::kIsRate);
}

}  // namespace podia::bench

#define PODIA_BENCH_FMA(NAME, ARCH)                                                                       \
  namespace podia::bench {                                                                                \
  void register_fma_##NAME() {                                                                            \
    benchmark::RegisterBenchmark("BM_FmaPeak<double," #NAME ">", BM_FmaPeak<xsimd::batch<double, ARCH>>); \
    benchmark::RegisterBenchmark("BM_FmaPeak<float," #NAME ">", BM_FmaPeak<xsimd::batch<float, ARCH>>);   \
    /* both cores at once (sum): the machine's own 2-thread scaling, beside the kernel's */               \
    benchmark::RegisterBenchmark("BM_FmaPeak<double," #NAME ">", BM_FmaPeak<xsimd::batch<double, ARCH>>)  \
        ->UseRealTime()                                                                                   \
        ->Threads(2);                                                                                     \
  }                                                                                                       \
  }
