// AVX-512 lane vectors (8 doubles / 16 floats); this file alone is compiled with -mavx512*.
// Its registration function is called only where xsimd::available_architectures() says so.
#include "bench/kernel_bench.hpp"
using podia_bench_d_avx512 = xsimd::batch<double, xsimd::avx512bw>;
using podia_bench_f_avx512 = xsimd::batch<float, xsimd::avx512bw>;
PODIA_BENCH_KERNELS(avx512, podia_bench_d_avx512, podia_bench_f_avx512)
