// SSE2 lane vectors (2 doubles / 4 floats): the x86-64 baseline.
#include "ensemble/chunk_impl.hpp"
PODIA_DEFINE_CHUNKS(chunk_sse2, xsimd::sse2)
