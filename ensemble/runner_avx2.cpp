// AVX2 lane vectors (4 doubles / 8 floats); this file alone is compiled with -mavx2 -mfma.
#include "ensemble/chunk_impl.hpp"
PODIA_DEFINE_CHUNKS(chunk_avx2, xsimd::avx2)
