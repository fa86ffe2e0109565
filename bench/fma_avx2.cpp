// FMA peak on 256-bit registers (fma3<avx2>: xsimd's fused kernel); compiled with -mavx2 -mfma.
#include "bench/fma_bench.hpp"
PODIA_BENCH_FMA(avx2, xsimd::fma3<xsimd::avx2>)
