#pragma once
/// One tube foot: geometry, active force and total force (docs/model.md §1 "Forces").
///
///   P_n = (x + d_n cos beta, y + d_n sin beta),  v_n = P_n - G_n,  l_n = |v_n|
///   sin theta_n = -v_n.x / l_n,  cos theta_n = v_n.y / l_n
///   Phi(s) = s / (L - Delta)       0 <= s < L - Delta
///          = (L - s) / Delta       L - Delta <= s < L
///          = 0                     otherwise         ==  max(0, min(s/(L-Delta), (L-s)/Delta))
///   push: F_a = +F_max Phi(l - l_min),  pull: F_a = -F_max Phi(l_max - l)
///   with a push/pull bias b the peaks are F_max (1 + m b): F_push = F_max (1 + b), F_pull = F_max (1 - b)
///   with m = +1 push / -1 pull both read  F_a = m F_max Phi(m (l - l_mid) + L/2)
///   F_n = F_a - k_p (l - l_o), acting on the body along v_n / l_n (only while attached).
#include "kernels/lane.hpp"
#include "kernels/params.hpp"
#include "kernels/state.hpp"

namespace podia {

/// Phi's two lines at s: rising s / (L - Delta) and falling (L - s) / Delta (inv_rise = 1 / (L -
/// Delta), inv_fall = 1 / Delta). Every form of Phi below, the one the body moves under and the one
/// the outputs report, is made of these, so there is one source of the profile.
template <class T>
struct PhiLines {
  T rise, fall;
};

template <class T>
PODIA_HDI inline PhiLines<T> phi_lines(const T& s, const T& L, const T& inv_rise, const T& inv_fall) {
  return {s * inv_rise, (L - s) * inv_fall};
}

/// Phi from its lines: max(0, min(rise, fall)).
template <class T>
PODIA_HDI inline T phi_of(const PhiLines<T>& k) {
  return lane::max(T(0), lane::min(k.rise, k.fall));
}

/// Phi(s): the Hill-type force-length profile, peak 1 at s = L - Delta.
template <class T>
PODIA_HDI inline T phi(const T& s, const LaneParams<T>& p) {
  return phi_of(phi_lines(s, p.L, p.inv_rise, p.inv_fall));
}

/// Phi(m (l - l_mid) + L/2): the profile factor of the active force of a foot of length l in
/// mode m (+1 push, -1 pull).
template <class T>
PODIA_HDI inline T active_profile(const T& l, const T& m, const LaneParams<T>& p) {
  return phi(lane::fma(m, l - p.l_mid, p.half_L), p);
}

/// Phi(m (l - l_mid) + L/2) on the piece `seg` (Feet::seg): with seg = 0 `active_profile`
/// (the same operations, so the same bits); else the rising or falling line, or 0, extended
/// beyond its piece. A trial holds each foot on one piece, so its right-hand side is smooth;
/// the kink functions (kernels/events.hpp) end the sub-step where a foot leaves its piece.
template <class T>
PODIA_HDI inline T held_profile(const T& l, const T& m, const T& seg, const LaneParams<T>& p) {
  const PhiLines<T> k = phi_lines(lane::fma(m, l - p.l_mid, p.half_L), p.L, p.inv_rise, p.inv_fall);
  const T held = lane::select(seg > T(2.5), k.fall, lane::select(seg > T(1.5), k.rise, T(0)));
  return lane::select(seg < T(0.5), phi_of(k), held);
}

/// Active force F_a of a foot of length l in mode m.
template <class T>
PODIA_HDI inline T active_force(const T& l, const T& m, const T& fmax, const LaneParams<T>& p) {
  return m * fmax * active_profile(l, m, p);
}

/// The peak force of a foot of per-foot F_max in mode m under the bias b: F_max (1 + m b).
/// At b = 0 the factor is exactly 1, so the product is F_max to the bit.
template <class T>
PODIA_HDI inline T peak_force(const T& fmax, const T& m, const LaneParams<T>& p) {
  return fmax * lane::fma(m, p.bias, T(1));
}

/// Foot n's amplitudes as `foot_load` reads them: amp = att (m F_max), the factor of Phi in
/// its active force (F_max read as the biased peak, `peak_force`), and akp = att k_p. They derive from att,
/// mode and fmax, and whoever changes those refreshes them (apply_foot_events, prime_events,
/// event_values_where). The products are those `att * active_force(...)` and `att * k_p` took, so the forces
/// keep their bits (att is 0 or 1, so att (m F_max) Phi = att ((m F_max) Phi), signed zeros too).
template <class T>
PODIA_HDI inline void foot_amplitudes(const LaneParams<T>& p, int n, const Feet<T>& f) {
  f.amp[n] = f.att[n] * (f.mode[n] * peak_force(f.fmax[n], f.mode[n], p));
  f.akp[n] = f.att[n] * p.kp;
}

/// Where foot n's body point is and how the foot lies.
template <class T>
struct FootGeometry {
  T ox, oy;  ///< body point offset P_n - (x, y) = d_n (cos beta, sin beta)
  T px, py;  ///< body point P_n
  T vx, vy;  ///< v_n = P_n - G_n
  T l;       ///< l_n
};

template <class T>
PODIA_HDI inline FootGeometry<T> foot_geometry(const T& x, const T& y, const T& cb, const T& sb, const T& dn,
                                               const T& gx, const T& gy) {
  FootGeometry<T> g;
  g.ox = dn * cb;
  g.oy = dn * sb;
  g.px = x + g.ox;
  g.py = y + g.oy;
  g.vx = g.px - gx;
  g.vy = g.py - gy;
  g.l = lane::sqrt(lane::fma(g.vx, g.vx, g.vy * g.vy));
  return g;
}

/// n - (N-1)/2, the offset of foot n in units of d: exact (a half-integer), so a loop over
/// the feet may step it by 1 instead of converting n each time.
template <class T>
PODIA_HDI inline T foot_index(int n, int feet) {
  using S = lane::scalar_t<T>;
  return T(S(n) - S(0.5) * S(feet - 1));
}

/// d_n = (n - (N-1)/2) d for every lane.
template <class T>
PODIA_HDI inline T foot_offset(int n, int feet, const LaneParams<T>& p) {
  return foot_index<T>(n, feet) * p.spacing;
}

/// What `foot_load` reads of a foot's geometry (FootGeometry less the body point).
template <class T>
struct FootPose {
  T ox, oy, vx, vy, l;
};

/// Feet per block of `body_rates`' foot loop. Each foot's chain is long (sqrt -> divide ->
/// force -> sum) but the feet are independent; written as one pass per foot, the out-of-order
/// window holds only a few feet's chains and the core waits on latency. So the loop takes a
/// block of feet's geometry (sqrt, divide) first, then their forces: the same operations in
/// the same order per foot and per sum, so the results do not change. (The event passes,
/// whose per-foot work is larger, measured slower blocked: BENCHMARKS.md.)
#if defined(__CUDA_ARCH__)
inline constexpr int foot_block = 1;
#else
inline constexpr int foot_block = 16;
#endif

/// Pose and 1 / l_n of feet n0 .. n0 + m - 1 into g[] and inv_l[] (arrays of foot_block);
/// returns m = min(foot_block, feet - n0).
template <class T>
PODIA_HD inline int foot_geometry_block(const LaneParams<T>& p, int feet, const Strided<T>& gx,
                                        const Strided<T>& gy, const T& x, const T& y, const T& cb,
                                        const T& sb, int n0, FootPose<T>* g, T* inv_l) {
  const int m = feet - n0 < foot_block ? feet - n0 : foot_block;
  T k = foot_index<T>(n0, feet);
  for (int j = 0; j < m; ++j) {
    const FootGeometry<T> a = foot_geometry(x, y, cb, sb, k * p.spacing, gx[n0 + j], gy[n0 + j]);
    g[j] = {a.ox, a.oy, a.vx, a.vy, a.l};
    k = k + T(1);
  }
  for (int j = 0; j < m; ++j) inv_l[j] = T(1) / g[j].l;
  return m;
}

}  // namespace podia
