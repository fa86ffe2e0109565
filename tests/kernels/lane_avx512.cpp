// The lane primitives on AVX-512 batches. Compiled alone with -mavx512* (tests/CMakeLists.txt)
// and with no test framework in it, so nothing inline that other files share is built for
// AVX-512 here; lane_test.cpp calls it only where the CPU has avx512bw.
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "kernels/lane.hpp"

namespace podia::test {
namespace {

// Bit k set: check k failed in some lane. The same checks as lane_test.cpp's scalar, SSE2 and
// AVX2 ones: 0 fma rounds once, 1 fnma rounds once, 2 fms rounds once, 3 fnma(+0, 1, -0) is -0,
// 4 fms(-0, 1, +0) is -0, 5 from_bits inverts bits on every lane pattern.
template <class T>
unsigned failures() {
  using S = lane::scalar_t<T>;
  const S u = std::is_same_v<S, double> ? std::ldexp(S(1), -30) : std::ldexp(S(1), -13);
  unsigned bad = 0;
  auto check = [&](int k, const T& v, auto&& ok) {
    alignas(64) S out[T::size];
    v.store_aligned(out);
    for (std::size_t i = 0; i < T::size; ++i)
      if (!ok(out[i])) bad |= 1u << k;
  };
  const T a(S(1) + u), b(S(1) - u), one(S(1));
  check(0, lane::fma(a, b, T(S(-1))), [&](S v) { return v == -u * u; });
  check(1, lane::fnma(a, b, one), [&](S v) { return v == u * u; });
  check(2, lane::fms(a, b, one), [&](S v) { return v == -u * u; });
  check(3, lane::fnma(T(S(0)), one, T(-S(0))), [](S v) { return v == S(0) && std::signbit(v); });
  check(4, lane::fms(T(-S(0)), one, T(S(0))), [](S v) { return v == S(0) && std::signbit(v); });
  for (unsigned pattern = 0; pattern < (1u << T::size); ++pattern)
    if (lane::bits(lane::from_bits<T>(pattern | (1u << T::size))) != pattern) bad |= 1u << 5;
  return bad;
}

}  // namespace

unsigned avx512_lane_failures_double() { return failures<xsimd::batch<double, xsimd::avx512bw>>(); }
unsigned avx512_lane_failures_float() { return failures<xsimd::batch<float, xsimd::avx512bw>>(); }

}  // namespace podia::test
