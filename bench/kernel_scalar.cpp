// Scalar lanes (one double / one float): the reference path, baseline flags.
#include "bench/kernel_bench.hpp"
PODIA_BENCH_KERNELS(scalar, double, float)
