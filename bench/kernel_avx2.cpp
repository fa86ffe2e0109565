// AVX2 lane vectors (4 doubles / 8 floats); this file alone is compiled with -mavx2 -mfma.
#include "bench/kernel_bench.hpp"
using podia_bench_d_avx2 = xsimd::batch<double, xsimd::avx2>;
using podia_bench_f_avx2 = xsimd::batch<float, xsimd::avx2>;
PODIA_BENCH_KERNELS(avx2, podia_bench_d_avx2, podia_bench_f_avx2)
