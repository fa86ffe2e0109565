// AVX-512 lane vectors (8 doubles / 16 floats); this file alone is compiled with -mavx512*.
#include "ensemble/chunk_impl.hpp"
PODIA_DEFINE_CHUNKS(chunk_avx512, xsimd::avx512bw)
