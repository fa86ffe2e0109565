#pragma once
/// One tube foot: geometry, active force and total force (MODEL.md §1 "Forces").
///
///   P_n = (x + d_n cos beta, y + d_n sin beta),  v_n = P_n - G_n,  l_n = |v_n|
///   sin theta_n = -v_n.x / l_n,  cos theta_n = v_n.y / l_n
///   Phi(s) = s / (L - Delta)       0 <= s < L - Delta
///          = (L - s) / Delta       L - Delta <= s < L
///          = 0                     otherwise         ==  max(0, min(s/(L-Delta), (L-s)/Delta))
///   push: F_a = +F_max Phi(l - l_min),  pull: F_a = -F_max Phi(l_max - l)
///   with m = +1 push / -1 pull both read  F_a = m F_max Phi(m (l - l_mid) + L/2)
///   F_n = F_a - k_p (l - l_o), acting on the body along v_n / l_n (only while attached).
#include "kernels/lane.hpp"
#include "kernels/params.hpp"

namespace podia {

/// Phi(s): the Hill-type force-length profile, peak 1 at s = L - Delta.
template <class T>
PODIA_HD inline T phi(const T& s, const LaneParams<T>& p) {
  return lane::max(T(0), lane::min(s * p.inv_rise, (p.L - s) * p.inv_fall));
}

/// Active force F_a of a foot of length l in mode m (+1 push, -1 pull).
template <class T>
PODIA_HD inline T active_force(const T& l, const T& m, const T& fmax, const LaneParams<T>& p) {
  return m * fmax * phi(m * (l - p.l_mid) + p.half_L, p);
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
PODIA_HD inline FootGeometry<T> foot_geometry(const T& x, const T& y, const T& cb, const T& sb,
                                              const T& dn, const T& gx, const T& gy) {
  FootGeometry<T> g;
  g.ox = dn * cb;
  g.oy = dn * sb;
  g.px = x + g.ox;
  g.py = y + g.oy;
  g.vx = g.px - gx;
  g.vy = g.py - gy;
  g.l = lane::sqrt(g.vx * g.vx + g.vy * g.vy);
  return g;
}

/// d_n = (n - (N-1)/2) d for every lane.
template <class T>
PODIA_HD inline T foot_offset(int n, int feet, const LaneParams<T>& p) {
  using S = lane::scalar_t<T>;
  return T(S(n) - S(0.5) * S(feet - 1)) * p.spacing;
}

}  // namespace podia
