#pragma once
/// sin and cos over any lane type, written once (Cody-Waite reduction to [-pi/4, pi/4], then
/// Taylor polynomials through x^15 / x^16, error below 1 ulp of double there).
/// Why not std::sin / xsimd::sin: the two round differently in the last bit, and a one-bit
/// difference in the tilt or the wavy terrain would make SIMD lanes drift from the scalar
/// reference. One polynomial makes every lane type, CUDA included, agree bit for bit.
/// Only the body tilt beta and the wavy terrain need it; no foot angle is ever a trig input.
#include <type_traits>

#include "kernels/lane.hpp"

namespace podia {

template <class T>
PODIA_HDI inline void sincos(const T& x, T& s, T& c) {
  using S = lane::scalar_t<T>;
  // k = nearest integer to x / (pi/2); r = x - k pi/2 in three exact-ish parts.
  const T k = lane::floor(lane::fma(x, T(S(0.636619772367581343076)), T(S(0.5))));
  // The body's tilt stays within |beta| < pi/4 (beta_max is 0.5): then k = 0 in every lane,
  // the reduction gives r = x exactly and the quadrant is 0, so both are skipped (same bits).
  const bool first_octant = lane::all(k == T(0));
  T r = x;
  if (!first_octant) {
    if constexpr (std::is_same_v<S, float>) {
      r = ((x - k * T(1.5703125f)) - k * T(4.837512969970703125e-4f)) - k * T(7.54978995489188216e-8f);
    } else {
      r = ((x - k * T(1.57079632673412561417e+00)) - k * T(6.07710050630396597660e-11)) -
          k * T(2.02226624879595063154e-21);
    }
  }
  const T r2 = r * r;
  // sin r = r (1 - r^2/3! + r^4/5! - ...), cos r = 1 - r^2/2! + ...
  T ps = T(S(-7.6471637318198164759e-13));  // -1/15!
  ps = lane::fma(ps, r2, T(S(1.6059043836821614599e-10)));
  ps = lane::fma(ps, r2, T(S(-2.5052108385441718775e-8)));
  ps = lane::fma(ps, r2, T(S(2.7557319223985890653e-6)));
  ps = lane::fma(ps, r2, T(S(-1.9841269841269841270e-4)));
  ps = lane::fma(ps, r2, T(S(8.3333333333333333333e-3)));
  ps = lane::fma(ps, r2, T(S(-1.6666666666666666667e-1)));
  const T sr = lane::fma(r * r2, ps, r);
  T pc = T(S(4.7794773323873852974e-14));  // 1/16!
  pc = lane::fma(pc, r2, T(S(-1.1470745597729724714e-11)));
  pc = lane::fma(pc, r2, T(S(2.0876756987868098979e-9)));
  pc = lane::fma(pc, r2, T(S(-2.7557319223985890653e-7)));
  pc = lane::fma(pc, r2, T(S(2.4801587301587301587e-5)));
  pc = lane::fma(pc, r2, T(S(-1.3888888888888888889e-3)));
  pc = lane::fma(pc, r2, T(S(4.1666666666666666667e-2)));
  pc = lane::fma(pc, r2, T(S(-0.5)));
  const T cr = lane::fma(r2, pc, T(1));
  if (first_octant) {
    s = sr;
    c = cr;
    return;
  }
  // Quadrant q = k mod 4 picks and signs the pair.
  const T q = k - T(4) * lane::floor(k * T(S(0.25)));
  const auto odd = (q == T(1)) || (q == T(3));
  const T s0 = lane::select(odd, cr, sr);
  const T c0 = lane::select(odd, sr, cr);
  s = lane::select(q >= T(2), -s0, s0);
  c = lane::select((q == T(1)) || (q == T(2)), -c0, c0);
}

/// cos and sin of one angle: a body state's tilt, the one trig input of a pass over the feet,
/// so the passes at one state can share it.
template <class T>
struct CosSin {
  T cos, sin;
};

template <class T>
PODIA_HDI inline CosSin<T> cos_sin(const T& x) {
  CosSin<T> r;
  sincos(x, r.sin, r.cos);
  return r;
}

template <class T>
PODIA_HD inline T sin(const T& x) {
  T s, c;
  sincos(x, s, c);
  return s;
}

/// atan over any lane type (Cephes' atan: reduction by tan(3 pi / 8) and tan(pi / 8), then a
/// rational approximation, error about 1 ulp of double). Written once for the same reason
/// as sincos: every lane type, CUDA included, gets the same bits. It serves the order
/// parameter's foot angles, which are sampled, never part of the dynamics.
template <class T>
PODIA_HD inline T atan(const T& v) {
  using S = lane::scalar_t<T>;
  const T a = lane::abs(v);
  const auto big = a > T(S(2.41421356237309504880));  // tan(3 pi / 8)
  const auto mid = !big && (a > T(S(0.66)));
  const T x =
      lane::select(big, T(-1) / lane::select(big, a, T(1)), lane::select(mid, (a - T(1)) / (a + T(1)), a));
  const T y0 =
      lane::select(big, T(S(1.57079632679489661923)), lane::select(mid, T(S(0.78539816339744830962)), T(0)));
  const T more = lane::select(big, T(S(6.123233995736765886130e-17)),
                              lane::select(mid, T(S(3.061616997868382943065e-17)), T(0)));
  const T z = x * x;
  T p = T(S(-8.750608600031904122785e-1));
  p = p * z + T(S(-1.615753718733365076637e1));
  p = p * z + T(S(-7.500855792314704667340e1));
  p = p * z + T(S(-1.228866684490136173410e2));
  p = p * z + T(S(-6.485021904942025371773e1));
  T q = z + T(S(2.485846490142306297962e1));
  q = q * z + T(S(1.650270098316988542046e2));
  q = q * z + T(S(4.328810604912902668951e2));
  q = q * z + T(S(4.853903996359136964868e2));
  q = q * z + T(S(1.945506571482613964425e2));
  const T r = y0 + (x + x * (z * p / q) + more);
  return lane::select(v < T(0), -r, r);
}

/// atan2(y, x) in (-pi, pi] from `atan`.
template <class T>
PODIA_HD inline T atan2(const T& y, const T& x) {
  using S = lane::scalar_t<T>;
  const T pi = T(S(3.14159265358979323846));
  const T base = podia::atan(y / lane::select(x == T(0), T(1), x));
  const T half = lane::select(y < T(0), T(S(-1.57079632679489661923)), T(S(1.57079632679489661923)));
  const T left = lane::select(y < T(0), base - pi, base + pi);
  return lane::select(x > T(0), base, lane::select(x < T(0), left, lane::select(y == T(0), T(0), half)));
}

}  // namespace podia
