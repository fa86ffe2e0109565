#pragma once
/// Lane types: the physics in kernels/ is written once over a lane type T, which is one of
///   double, float                      -- the scalar reference (and one CUDA thread's value),
///   xsimd::batch<double|float, Arch>   -- W instances in lockstep on SIMD lanes.
/// Everything a kernel needs beyond + - * / and comparisons is here, with one overload per
/// kind of lane, so the kernels never branch on data: per-lane differences are masks and
/// `select`, not `if` (docs/design.md, rule 3).
///
/// min/max are written as selects so NaN behaves the same on every lane type, and no libm
/// function appears except fma: sqrt, division, floor and fma (a b + c with one rounding)
/// are correctly rounded everywhere, which keeps the SIMD lanes bit-identical to the scalar
/// path. `fma` is the fused instruction where the lane type's unit has one (AVX-512, AVX2
/// with FMA3, CUDA, a scalar compiled with -mfma) and libm's correctly rounded fma
/// elsewhere (SSE2 lanes, a baseline scalar): slower there, never different.
#include <cmath>
#include <cstddef>
#include <type_traits>

#if defined(__CUDACC__)
#define PODIA_HD __host__ __device__
#define PODIA_HDI __host__ __device__
#else
#define PODIA_HD
/// For the small per-foot functions: always inlined, so a foot's arithmetic stays in
/// registers (GCC's size heuristics otherwise outline foot_load once it holds a few fmas).
#define PODIA_HDI [[gnu::always_inline]]
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#include <xsimd/xsimd.hpp>
#endif

namespace podia::lane {

template <class T>
struct scalar_of {
  using type = T;
};
template <class T>
inline constexpr std::size_t width = 1;
#if !defined(__CUDACC__)
template <class T, class A>
struct scalar_of<xsimd::batch<T, A>> {
  using type = T;
};
template <class T, class A>
inline constexpr std::size_t width<xsimd::batch<T, A>> = xsimd::batch<T, A>::size;
#endif
/// The floating-point type of one lane.
template <class T>
using scalar_t = typename scalar_of<T>::type;

// ---- scalars ---------------------------------------------------------------------------
template <class S, std::enable_if_t<std::is_floating_point_v<S>, int> = 0>
PODIA_HD inline S select(bool m, S a, S b) {
  return m ? a : b;
}
PODIA_HD inline bool any(bool m) { return m; }
PODIA_HD inline bool all(bool m) { return m; }
PODIA_HD inline double sqrt(double x) { return ::sqrt(x); }
PODIA_HD inline float sqrt(float x) { return ::sqrtf(x); }
PODIA_HD inline double floor(double x) { return ::floor(x); }
PODIA_HD inline float floor(float x) { return ::floorf(x); }
PODIA_HD inline double abs(double x) { return ::fabs(x); }
PODIA_HD inline float abs(float x) { return ::fabsf(x); }
PODIA_HD inline double fma(double a, double b, double c) { return ::fma(a, b, c); }
PODIA_HD inline float fma(float a, float b, float c) { return ::fmaf(a, b, c); }
/// c - a b and a b - c, rounded once: fma(-a, b, c) and fma(a, b, -c) (negation is exact).
PODIA_HD inline double fnma(double a, double b, double c) { return ::fma(-a, b, c); }
PODIA_HD inline float fnma(float a, float b, float c) { return ::fmaf(-a, b, c); }
PODIA_HD inline double fms(double a, double b, double c) { return ::fma(a, b, -c); }
PODIA_HD inline float fms(float a, float b, float c) { return ::fmaf(a, b, -c); }
/// The lanes where m holds, as bits (lane k is bit k): host-side bookkeeping over lanes.
PODIA_HD inline unsigned bits(bool m) { return m ? 1u : 0u; }
#if defined(__CUDACC__)
/// The inverse of `bits` for one lane (the only lane type device code has): bit 0 of b.
template <class T>
PODIA_HD inline bool from_bits(unsigned b) {
  return (b & 1u) != 0;
}
#endif

// ---- SIMD batches ----------------------------------------------------------------------
#if !defined(__CUDACC__)
template <class T, class A>
inline xsimd::batch<T, A> select(const xsimd::batch_bool<T, A>& m, const xsimd::batch<T, A>& a,
                                 const xsimd::batch<T, A>& b) {
  return xsimd::select(m, a, b);
}
template <class T, class A>
inline bool any(const xsimd::batch_bool<T, A>& m) {
  return xsimd::any(m);
}
template <class T, class A>
inline bool all(const xsimd::batch_bool<T, A>& m) {
  return xsimd::all(m);
}
template <class T, class A>
inline xsimd::batch<T, A> sqrt(const xsimd::batch<T, A>& x) {
  return xsimd::sqrt(x);
}
template <class T, class A>
inline xsimd::batch<T, A> floor(const xsimd::batch<T, A>& x) {
  return xsimd::floor(x);
}
template <class T, class A>
inline xsimd::batch<T, A> abs(const xsimd::batch<T, A>& x) {
  return xsimd::abs(x);
}
/// The three fused multiply-adds: a b + c, c - a b, a b - c.
enum class Fused { add, neg_add, sub };

/// a b + c, c - a b or a b - c, rounded once: the unit's fused instruction, or libm's fma lane
/// by lane where it has none. (xsimd 8.1's fma, fnma and fms are a multiply and an add on
/// AVX-512 and SSE2 batches; and a written fma(-a, b, c) costs a negation, which xsimd 8.1
/// does on an AVX-512 batch as 0 - a, turning -0 into +0 where the scalar path's -a does not.)
template <Fused Op, class T, class A>
[[gnu::always_inline]] inline xsimd::batch<T, A> fused(const xsimd::batch<T, A>& a,
                                                       const xsimd::batch<T, A>& b,
                                                       const xsimd::batch<T, A>& c) {
  using Bt = xsimd::batch<T, A>;
  constexpr bool d = std::is_same_v<T, double>;
#if defined(__x86_64__) || defined(__i386__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
    if constexpr (Op == Fused::add && d)
      return Bt(_mm512_fmadd_pd(a, b, c));
    else if constexpr (Op == Fused::add)
      return Bt(_mm512_fmadd_ps(a, b, c));
    else if constexpr (Op == Fused::neg_add && d)
      return Bt(_mm512_fnmadd_pd(a, b, c));
    else if constexpr (Op == Fused::neg_add)
      return Bt(_mm512_fnmadd_ps(a, b, c));
    else if constexpr (d)
      return Bt(_mm512_fmsub_pd(a, b, c));
    else
      return Bt(_mm512_fmsub_ps(a, b, c));
  }
#if defined(__FMA__)
  else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
    if constexpr (Op == Fused::add && d)
      return Bt(_mm256_fmadd_pd(a, b, c));
    else if constexpr (Op == Fused::add)
      return Bt(_mm256_fmadd_ps(a, b, c));
    else if constexpr (Op == Fused::neg_add && d)
      return Bt(_mm256_fnmadd_pd(a, b, c));
    else if constexpr (Op == Fused::neg_add)
      return Bt(_mm256_fnmadd_ps(a, b, c));
    else if constexpr (d)
      return Bt(_mm256_fmsub_pd(a, b, c));
    else
      return Bt(_mm256_fmsub_ps(a, b, c));
  } else if constexpr (std::is_base_of_v<xsimd::sse2, A>) {
    if constexpr (Op == Fused::add && d)
      return Bt(_mm_fmadd_pd(a, b, c));
    else if constexpr (Op == Fused::add)
      return Bt(_mm_fmadd_ps(a, b, c));
    else if constexpr (Op == Fused::neg_add && d)
      return Bt(_mm_fnmadd_pd(a, b, c));
    else if constexpr (Op == Fused::neg_add)
      return Bt(_mm_fnmadd_ps(a, b, c));
    else if constexpr (d)
      return Bt(_mm_fmsub_pd(a, b, c));
    else
      return Bt(_mm_fmsub_ps(a, b, c));
  }
#endif
  else
#endif
  {  // no fused unit: lane by lane, libm's correctly rounded fma (negations are exact)
    alignas(64) T x[Bt::size], y[Bt::size], z[Bt::size];
    a.store_aligned(x);
    b.store_aligned(y);
    c.store_aligned(z);
    for (std::size_t i = 0; i < Bt::size; ++i)
      x[i] = Op == Fused::add       ? std::fma(x[i], y[i], z[i])
             : Op == Fused::neg_add ? std::fma(-x[i], y[i], z[i])
                                    : std::fma(x[i], y[i], -z[i]);
    return Bt::load_aligned(x);
  }
}
template <class T, class A>
[[gnu::always_inline]] inline xsimd::batch<T, A> fma(const xsimd::batch<T, A>& a, const xsimd::batch<T, A>& b,
                                                     const xsimd::batch<T, A>& c) {
  return fused<Fused::add>(a, b, c);
}
template <class T, class A>
[[gnu::always_inline]] inline xsimd::batch<T, A> fnma(const xsimd::batch<T, A>& a,
                                                      const xsimd::batch<T, A>& b,
                                                      const xsimd::batch<T, A>& c) {
  return fused<Fused::neg_add>(a, b, c);
}
template <class T, class A>
[[gnu::always_inline]] inline xsimd::batch<T, A> fms(const xsimd::batch<T, A>& a, const xsimd::batch<T, A>& b,
                                                     const xsimd::batch<T, A>& c) {
  return fused<Fused::sub>(a, b, c);
}

/// The lanes where m holds, as bits (lane k is bit k): one movemask, or the mask register.
template <class T, class A>
inline unsigned bits(const xsimd::batch_bool<T, A>& m) {
#if defined(__x86_64__) || defined(__i386__)
  constexpr bool d = std::is_same_v<T, double>;
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>)  // the mask register itself
    return unsigned(m.data);
  else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
    if constexpr (d)
      return unsigned(_mm256_movemask_pd(m));
    else
      return unsigned(_mm256_movemask_ps(m));
  } else if constexpr (std::is_base_of_v<xsimd::sse2, A>) {
    if constexpr (d)
      return unsigned(_mm_movemask_pd(m));
    else
      return unsigned(_mm_movemask_ps(m));
  } else
#endif
  {
    constexpr std::size_t W = xsimd::batch_bool<T, A>::size;
    alignas(64) bool b[W];
    m.store_aligned(b);
    unsigned r = 0;
    for (std::size_t k = 0; k < W; ++k) r |= unsigned(b[k]) << k;
    return r;
  }
}

/// The inverse of `bits`: the mask whose lane k holds bit k of b (bits above the width are
/// ignored). The mask register itself, or one integer compare: a mask built from scalar
/// stores and a vector reload stalls on the failed store-to-load forwarding.
template <class T>
inline auto from_bits(unsigned b) {
  if constexpr (width<T> == 1) {
    return (b & 1u) != 0;
  } else {
    using S = scalar_t<T>;
    using M = typename T::batch_bool_type;
    using A = typename T::arch_type;
    constexpr std::size_t W = T::size;
#if defined(__x86_64__) || defined(__i386__)
    constexpr bool d = std::is_same_v<S, double>;
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
      return M(typename M::register_type(b & ((1u << W) - 1u)));
    } else if constexpr (std::is_base_of_v<xsimd::avx2, A>) {
      if constexpr (d) {
        const __m256i w = _mm256_setr_epi64x(1, 2, 4, 8);
        return M(_mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(b), w), w)));
      } else {
        const __m256i w = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        return M(_mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(b)), w), w)));
      }
    } else
#endif
    {
      alignas(64) S f[W];
      for (std::size_t k = 0; k < W; ++k) f[k] = (b >> k) & 1u ? S(1) : S(0);
      return M(T::load_aligned(f) > T(S(0.5)));
    }
  }
}
#endif

// ---- the same instructions for every lane type ----------------------------------------
template <class T>
PODIA_HD inline T min(const T& a, const T& b) {
  return lane::select(a < b, a, b);
}
template <class T>
PODIA_HD inline T max(const T& a, const T& b) {
  return lane::select(a > b, a, b);
}
#if !defined(__CUDACC__) && (defined(__x86_64__) || defined(__i386__))
/// x86's min/max instructions compute exactly a < b ? a : b and a > b ? a : b (NaN and
/// signed zeros included: the second operand wherever the compare is false), in one
/// instruction instead of a compare and a blend; xsimd 8.1 emits them as min(a, b), max(a, b)
/// on SSE2, AVX and AVX-512 (elsewhere its argument order is not promised: the select stays).
template <class T, class A>
[[gnu::always_inline]] inline xsimd::batch<T, A> min(const xsimd::batch<T, A>& a,
                                                     const xsimd::batch<T, A>& b) {
  return xsimd::min(a, b);
}
template <class T, class A>
[[gnu::always_inline]] inline xsimd::batch<T, A> max(const xsimd::batch<T, A>& a,
                                                     const xsimd::batch<T, A>& b) {
  return xsimd::max(a, b);
}
#endif
template <class T>
PODIA_HD inline T clamp(const T& x, const T& lo, const T& hi) {
  return min(max(x, lo), hi);
}
/// True where x is neither infinite nor NaN (x - x is 0 only for finite x).
template <class T>
PODIA_HD inline auto finite(const T& x) {
  return (x - x) == T(0);
}
/// 1 where m holds, 0 elsewhere: flags stored as numbers in the state arrays.
template <class T, class M>
PODIA_HD inline T flag(const M& m) {
  return lane::select(m, T(1), T(0));
}

}  // namespace podia::lane
