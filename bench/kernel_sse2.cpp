// SSE2 lane vectors (2 doubles / 4 floats): the x86-64 baseline.
#include "bench/kernel_bench.hpp"
using podia_bench_d_sse2 = xsimd::batch<double, xsimd::sse2>;
using podia_bench_f_sse2 = xsimd::batch<float, xsimd::sse2>;
PODIA_BENCH_KERNELS(sse2, podia_bench_d_sse2, podia_bench_f_sse2)
