#pragma once
// The counter-based draws live in kernels/random.hpp. This forward is kept only for
// apps/reproduce_cmd.cpp, which includes it by this name until its rewrite names kernels/.
// Include kernels/random.hpp instead.
#include "kernels/random.hpp"
