#pragma once
/// The phi functions of exponential integrators, over any lane type (docs/model.md "Scheme").
///
///   phi_0(z) = e^z,  phi_{k+1}(z) = (phi_k(z) - 1/k!) / z,  phi_k(0) = 1/k!
///   phi_k(z) = sum_{j >= 0} z^j / (j + k)!
///
/// Computed stably per lane: for |z| <= 1 the series of phi_4 (16 terms: the 17th is below
/// 1/20! = 4e-19 of phi_4's 1/24, so under half an ulp), then the downward recurrence
/// phi_k = 1/k! + z phi_{k+1}, which damps errors by |z| <= 1 per step; for |z| > 1, e^z and
/// the upward recurrence phi_{k+1} = (phi_k - 1/k!) / z, which damps them by 1/|z| < 1 (the
/// cancellation phi_k - 1/k! loses at most a few bits near |z| = 1). Both branches are
/// computed in every lane and one selected, so every lane runs the same instructions.
/// e^z is std::exp per lane (glibc's is correctly rounded in practice; the CUDA build uses the
/// device's exp, so GPU and CPU results may differ in the last bit where |z| > 1).
#include <cmath>

#include "kernels/lane.hpp"

namespace podia {

template <class T>
struct Phis {
  T p0, p1, p2, p3, p4;  ///< phi_0 .. phi_4 at one z
};

/// e^z per lane (the same libm call for every lane type, so SIMD lanes match the scalar path).
template <class T>
PODIA_HD inline T lane_exp(const T& z) {
  using S = lane::scalar_t<T>;
  if constexpr (lane::width<T> == 1) {
#if defined(__CUDA_ARCH__)
    return T(::exp(z));  // the device's overload for T
#else
    return T(std::exp(z));  // expf for float, as the lanes below: ::exp would round e^z twice
#endif
  } else {
    constexpr std::size_t W = lane::width<T>;
    alignas(64) S v[W];
    z.store_aligned(v);
    for (std::size_t i = 0; i < W; ++i) v[i] = S(std::exp(v[i]));
    return T::load_aligned(v);
  }
}

/// phi_0 .. phi_4 at z <= 0 (any z works; the scheme needs z = -lambda h <= 0).
template <class T>
PODIA_HD inline Phis<T> phis(const T& z) {
  using S = lane::scalar_t<T>;
  const T c1 = T(S(1)), c2 = T(S(0.5)), c3 = T(S(1.0 / 6.0));
  const auto small = lane::abs(z) <= T(S(1));
  // series branch: phi_4 = sum_{j=0}^{15} z^j / (j + 4)!, Horner from the top
  const T zs = lane::select(small, z, T(S(0)));
  T s4 = T(S(8.22063524662433e-18));                     // 1/19!
  s4 = lane::fma(s4, zs, T(S(1.5619206968586225e-16)));  // 1/18!
  s4 = lane::fma(s4, zs, T(S(2.8114572543455206e-15)));  // 1/17!
  s4 = lane::fma(s4, zs, T(S(4.779477332387385e-14)));   // 1/16!
  s4 = lane::fma(s4, zs, T(S(7.647163731819816e-13)));   // 1/15!
  s4 = lane::fma(s4, zs, T(S(1.1470745597729725e-11)));  // 1/14!
  s4 = lane::fma(s4, zs, T(S(1.6059043836821613e-10)));  // 1/13!
  s4 = lane::fma(s4, zs, T(S(2.08767569878681e-09)));    // 1/12!
  s4 = lane::fma(s4, zs, T(S(2.505210838544172e-08)));   // 1/11!
  s4 = lane::fma(s4, zs, T(S(2.755731922398589e-07)));   // 1/10!
  s4 = lane::fma(s4, zs, T(S(2.7557319223985893e-06)));  // 1/9!
  s4 = lane::fma(s4, zs, T(S(2.48015873015873e-05)));    // 1/8!
  s4 = lane::fma(s4, zs, T(S(0.0001984126984126984)));   // 1/7!
  s4 = lane::fma(s4, zs, T(S(0.001388888888888889)));    // 1/6!
  s4 = lane::fma(s4, zs, T(S(0.008333333333333333)));    // 1/5!
  s4 = lane::fma(s4, zs, T(S(0.041666666666666664)));    // 1/4!
  const T s3 = lane::fma(zs, s4, c3);
  const T s2 = lane::fma(zs, s3, c2);
  const T s1 = lane::fma(zs, s2, c1);
  const T s0 = lane::fma(zs, s1, c1);
  if (lane::all(small)) return {s0, s1, s2, s3, s4};
  // exponential branch (the series lanes take z = -2 here, then keep their own values)
  const T zb = lane::select(small, T(S(-2)), z);
  const T e = lane_exp(zb);
  const T b1 = (e - c1) / zb;
  const T b2 = (b1 - c1) / zb;
  const T b3 = (b2 - c2) / zb;
  const T b4 = (b3 - c3) / zb;
  return {lane::select(small, s0, e), lane::select(small, s1, b1), lane::select(small, s2, b2),
          lane::select(small, s3, b3), lane::select(small, s4, b4)};
}

}  // namespace podia
