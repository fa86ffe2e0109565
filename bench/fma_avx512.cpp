// FMA peak on 512-bit registers; compiled with -mavx512* -ffp-contract=fast (see fma_bench.hpp).
#include "bench/fma_bench.hpp"
PODIA_BENCH_FMA(avx512, xsimd::avx512bw)
