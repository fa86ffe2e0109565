#pragma once
/// Event functions and their location inside a step (docs/model.md §6).
///
/// Per foot n, each function is oriented so that its event is the crossing to g > 0:
///   A  attached:  g = l_n - l_max                                   (detach)
///      detached:  g = min(t - ready_n, l_max - s_ray(P_n))          (reattach: recovery over and
///                 the swing ray from P_n at theta+ = e Delta_theta lands within l_max)
///   B  attached:  g = m_n e sin(theta_n) - eps = -m_n e v_n.x / l_n - eps
///                 (wrong mode by more than the hysteresis band eps: switch push/pull)
///   C             g = y_t(P_n.x) - P_n.y                             (body point touches terrain)
///   Ke attached:  Ke = l_n - l_min                                   (Phi's kink at s = 0 pushing,
///                                                                     s = L pulling)
///   Kp attached:  Kp = s / (L - Delta) - (L - s) / Delta             (Phi's peak, s = L - Delta)
///      detached:  Ke = Kp = -1 (no force, no kink); s = m_n (l_n - l_mid) + L/2. The third
///      kink, l_n = l_max, is detach (A). Ke and Kp fire on a change of sign either way
///      (oriented by the side the sub-step starts on); their signs name the piece of Phi the
///      next trial holds the foot on (`kink_piece`), and a kink event changes nothing else.
///      Rates: dKe = dl_n/dt = dA, dKp = m_n dA (1/(L - Delta) + 1/Delta).
///   D  attached:  D = -F_n - adhesion                                (let go: tension past the
///                                                                     adhesion limit)
///   Fr attached:  Fr = min(F_n, F_n (|v_n.x| - mu v_n.y) / l_n)      (let go: compressed and its
///                                                                     load outside the friction
///                                                                     cone, tangential > mu normal)
///      detached:  D = Fr = -1. F_n is the foot's load along v_n (> 0 compression, < 0 tension).
///      With a finite limit a detached foot's A also holds min(..., hold - 2 tol): it plants
///      only where the new foot would hold (`landing_hold` > 0), so a foot that cannot hold
///      does not plant and let go again and again. D and Fr are evaluated only when some lane
///      has a finite limit (LaneParams::grip), so the default passes none of this.
/// with rates dA = dl_n/dt = v_n . dP_n/dt / l_n and dB = -m_n e (dP_n.x - v_n.x dA / l_n) / l_n.
///
/// Location: from g at the sub-step's ends (g0, g1) and, for A and B of an attached foot, their
/// rates there, the cubic Hermite interpolant of g is solved by Newton from the secant root;
/// the other functions use the secant root. A function already >= 0 at the start fires at 0;
/// Ke and Kp at 0 count as positive (a lane on a kink moving down fires once, at 0).
#include <limits>

#include "kernels/body.hpp"
#include "kernels/foot.hpp"
#include "kernels/state.hpp"
#include "kernels/trig.hpp"

namespace podia {

/// Sentinel fraction meaning "no event in this step".
inline constexpr double no_event = 2.0;

template <class T>
struct FootEvents {
  T A, B, C, dA, dB;
  T Ke, Kp;  ///< the kink functions (their rates follow from dA)
  T D, Fr;   ///< the grip functions (adhesion, friction), when LaneParams::grip
};

/// The margin grip checks keep (a landing must hold by `grip_tol`, its A fires at 2 tol): well
/// above the rounding between a landing's load and the new foot's.
template <class T>
PODIA_HDI inline T grip_tol() {
  using S = lane::scalar_t<T>;
  return T(S(sizeof(S) == 4 ? 1e-5 : 1e-9));
}

/// The grip functions of an attached foot with load F along v = (vx, vy) (1 / l_n = inv_l):
/// D = -F - adhesion and Fr = min(F, F (|vx| - mu vy) / l_n). A lane without a limit has
/// D = Fr = -inf (never fires; and `landing_hold` is +inf there, so min() leaves A's bits).
template <class T>
PODIA_HDI inline void grip_functions(const LaneParams<T>& p, const T& F, const T& vx, const T& vy,
                                     const T& inv_l, T& D, T& Fr) {
  using S = lane::scalar_t<T>;
  const T minus_inf = T(-std::numeric_limits<S>::infinity());
  D = lane::select(lane::finite(p.adhesion), -F - p.adhesion, minus_inf);
  const T cone = lane::fnma(p.friction, vy, lane::abs(vx)) * inv_l;
  Fr = lane::select(lane::finite(p.friction), lane::min(F, F * cone), minus_inf);
}

/// Foot n's load along v_n (compression > 0), with Phi as written (not the held piece, Feet::seg,
/// which is bookkeeping of the trial: on its piece the two agree, and so D and Fr are functions
/// of the state alone, whatever round or lane computes them).
template <class T, class G>
PODIA_HDI inline T foot_force(const LaneParams<T>& p, int n, const Feet<T>& f, const G& g) {
  const T fa = f.amp[n] * active_profile(g.l, f.mode[n], p);
  return lane::fnma(f.akp[n], g.l - p.l_o, fa);
}

/// How far a foot planted by a swing ray of length s (pulling, l = s, at Delta_theta) would be
/// from letting go at once: -max(D, Fr) of the new foot (> 0: it holds); -1 where s is not finite.
template <class T>
PODIA_HDI inline T landing_hold(const LaneParams<T>& p, const T& fmax, const T& s) {
  const T m = T(-1);
  const T F = lane::fnma(p.kp, s - p.l_o, active_force(s, m, peak_force(fmax, m, p), p));
  T D, Fr;
  grip_functions(p, F, p.sin_dtheta, p.cos_dtheta, T(1), D, Fr);
  return lane::select(lane::finite(s), -lane::max(D, Fr), T(-1));
}

/// The reattachment ray of a foot at body point (px, py): distance to the terrain along
/// u = (e sin Delta_theta, -cos Delta_theta).
template <class T, class Ter>
PODIA_HDI inline T swing_ray(const LaneParams<T>& p, const Ter& terrain, const T& px, const T& py) {
  return terrain.ray(px, py, p.e * p.sin_dtheta, -p.cos_dtheta, p.l_max);
}

/// The three event functions of foot n (and the rates of A and B) at body state s, time t,
/// from the foot's geometry g and 1 / l_n.
template <class T, class Ter>
PODIA_HDI inline FootEvents<T> foot_events(const LaneParams<T>& p, int n, const Feet<T>& f,
                                           const Ter& terrain, const Body<T>& s, const FootGeometry<T>& g,
                                           const T& inv_l, const T& t) {
  const T dpx = lane::fnma(g.oy, s.w, s.vx), dpy = lane::fma(g.ox, s.w, s.vy);
  const T dl = lane::fma(g.vx, dpx, g.vy * dpy) * inv_l;
  const T minus_me = f.mode[n] * -p.e;  // -(m e), exactly: m and e are +-1
  const auto attached = f.att[n] > T(0.5);
  FootEvents<T> ev;
  ev.A = g.l - p.l_max;
  ev.dA = dl;
  ev.B = minus_me * g.vx * inv_l - p.switch_band;
  ev.dB = minus_me * lane::fnma(g.vx * dl, inv_l, dpx) * inv_l;
  if (!lane::all(attached)) {  // only lanes with this foot detached pay for the ray
    const T reach = swing_ray(p, terrain, g.px, g.py);
    T attach = lane::min(t - f.ready[n], p.l_max - reach);
    if (p.grip) attach = lane::min(attach, landing_hold(p, f.fmax[n], reach) - T(2) * grip_tol<T>());
    ev.A = lane::select(attached, ev.A, attach);
    ev.dA = lane::select(attached, ev.dA, T(0));
    ev.B = lane::select(attached, ev.B, T(-1));
    ev.dB = lane::select(attached, ev.dB, T(0));
  }
  {  // kinks: Phi's two breaks inside the stroke
    const T s = lane::fma(f.mode[n], g.l - p.l_mid, p.half_L);
    ev.Ke = g.l - p.l_min;
    ev.Kp = lane::fms(s, p.inv_rise, (p.L - s) * p.inv_fall);
    if (!lane::all(attached)) {
      ev.Ke = lane::select(attached, ev.Ke, T(-1));
      ev.Kp = lane::select(attached, ev.Kp, T(-1));
    }
  }
  if (p.grip) {  // adhesion and friction
    grip_functions(p, foot_force(p, n, f, g), g.vx, g.vy, inv_l, ev.D, ev.Fr);
    if (!lane::all(attached)) {
      ev.D = lane::select(attached, ev.D, T(-1));
      ev.Fr = lane::select(attached, ev.Fr, T(-1));
    }
  }
  ev.C = terrain.height(g.px) - g.py;
  return ev;
}

/// The same, computing the geometry.
template <class T, class Ter>
PODIA_HD inline FootEvents<T> foot_events(const LaneParams<T>& p, int n, int feet, const Feet<T>& f,
                                          const Ter& terrain, const Body<T>& s, const T& cb, const T& sb,
                                          const T& t) {
  const FootGeometry<T> g = foot_geometry(s.x, s.y, cb, sb, foot_offset(n, feet, p), f.gx[n], f.gy[n]);
  return foot_events(p, n, f, terrain, s, g, T(1) / g.l, t);
}

/// The kink function's start value after a located sub-step: k (its value at the new state)
/// where no kink fired, or where k already lies on the side of `k_end` (the trial's end value,
/// past the crossing); else the smallest normal number of k_end's sign, so the next sub-step
/// starts past the kink and does not find the same crossing again at a fraction of ~1e-16.
template <class T, class M>
PODIA_HDI inline T kink_side(const T& k, const T& k_end, const M& fired) {
  using S = lane::scalar_t<T>;
  const T tiny = T(std::numeric_limits<S>::min());
  const auto short_of = fired && !(k * k_end > T(0));
  return lane::select(short_of, lane::select(k_end > T(0), tiny, -tiny), k);
}

/// The piece of Phi (Feet::seg) that kink functions of these signs name: 1 zero (Ke < 0:
/// l < l_min), 2 rising (Kp < 0), 3 falling.
template <class T>
PODIA_HDI inline T kink_piece(const T& ke, const T& kp) {
  return lane::select(ke < T(0), T(1), lane::select(kp < T(0), T(2), T(3)));
}

/// Writes the event functions at state s (time t) into the scratch: the values a sub-step
/// starting there compares against. With `rates`, the body's rates at s come out too, from
/// the same geometry pass (the next trial's first stage).
/// `tilt`, when given, is cos_sin(s.beta) already in hand.
/// `kink_at`, when given, is the fraction at which each lane's sub-step just ended (a value no
/// fraction takes where none did): a foot whose kink fired there is put on the far side of it
/// (`kink_side`), since the located state may lie a rounding error short of the kink.
/// With `pieces`, each foot's piece of Phi (Feet::seg) is set from the new kink values before
/// its load is taken, so the rates handed on are those of the piece the next trial holds.
template <class T, class Ter>
PODIA_HD inline void event_values(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                  const Body<T>& s, const T& t, const EventScratch<T>& ev,
                                  Body<T>* rates = nullptr, const CosSin<T>* tilt = nullptr,
                                  const T* kink_at = nullptr, bool pieces = false) {
  const CosSin<T> cs = tilt ? *tilt : cos_sin(s.beta);
  const T &cb = cs.cos, &sb = cs.sin;
  FootLoad<T> sum{T(0), T(0), T(0), T(0)};
  T k = foot_index<T>(0, feet);
  for (int n = 0; n < feet; ++n, k = k + T(1)) {
    const FootGeometry<T> g = foot_geometry(s.x, s.y, cb, sb, k * p.spacing, f.gx[n], f.gy[n]);
    const T inv_l = T(1) / g.l;
    const FootEvents<T> e = foot_events(p, n, f, terrain, s, g, inv_l, t);
    ev.gKe[n] = kink_at ? kink_side(e.Ke, ev.gKe[n], ev.fracKe[n] == *kink_at) : e.Ke;
    ev.gKp[n] = kink_at ? kink_side(e.Kp, ev.gKp[n], ev.fracKp[n] == *kink_at) : e.Kp;
    if (pieces) f.seg[n] = kink_piece(ev.gKe[n], ev.gKp[n]);
    if (rates) add_load(sum, foot_load(p, n, f, s, g, inv_l));
    ev.gA[n] = e.A;
    ev.gB[n] = e.B;
    ev.gC[n] = e.C;
    ev.dA[n] = e.dA;
    ev.dB[n] = e.dB;
    if (p.grip) {
      ev.gD[n] = e.D;
      ev.gF[n] = e.Fr;
    }
  }
  if (rates) *rates = rates_from(p, s, sum);
}

/// The same, only for the lanes of `where` (a lane refilled with a new run); the others keep
/// their values bit for bit. Like prime_events, it also brings every foot's amplitudes in line
/// with the new runs' att, mode and fmax (`foot_amplitudes`; unchanged in the other lanes).
template <class T, class Ter, class M>
PODIA_HD inline void event_values_where(const LaneParams<T>& p, int feet, const Feet<T>& f,
                                        const Ter& terrain, const Body<T>& s, const T& t,
                                        const EventScratch<T>& ev, const M& where) {
  T cb, sb;
  sincos(s.beta, sb, cb);
  for (int n = 0; n < feet; ++n) {
    foot_amplitudes(p, n, f);  // the same values in the other lanes
    const FootEvents<T> e = foot_events(p, n, feet, f, terrain, s, cb, sb, t);
    ev.gA[n] = lane::select(where, e.A, ev.gA[n]);
    ev.gB[n] = lane::select(where, e.B, ev.gB[n]);
    ev.gC[n] = lane::select(where, e.C, ev.gC[n]);
    ev.dA[n] = lane::select(where, e.dA, ev.dA[n]);
    ev.dB[n] = lane::select(where, e.dB, ev.dB[n]);
    ev.gKe[n] = lane::select(where, e.Ke, ev.gKe[n]);
    ev.gKp[n] = lane::select(where, e.Kp, ev.gKp[n]);
    if (p.grip) {
      ev.gD[n] = lane::select(where, e.D, ev.gD[n]);
      ev.gF[n] = lane::select(where, e.Fr, ev.gF[n]);
    }
  }
}

/// Fraction s in [0, 1] of the sub-step at which g crosses zero, given g0 < 0 < g1;
/// with rates (m0, m1 = h g') it solves the cubic Hermite interpolant in the lanes of
/// `newton` (the others keep the secant root).
template <class T, class M>
PODIA_HD inline T crossing(const T& g0, const T& g1, const T& m0, const T& m1, bool hermite,
                           const M& newton) {
  T s = g0 / (g0 - g1);
  if (hermite && lane::any(newton)) {
    for (int it = 0; it < 2; ++it) {
      const T s2 = s * s, s3 = s2 * s;
      const T H = (T(2) * s3 - T(3) * s2 + T(1)) * g0 + (s3 - T(2) * s2 + s) * m0 +
                  (T(3) * s2 - T(2) * s3) * g1 + (s3 - s2) * m1;
      const T dH = (T(6) * s2 - T(6) * s) * (g0 - g1) + (T(3) * s2 - T(4) * s + T(1)) * m0 +
                   (T(3) * s2 - T(2) * s) * m1;
      const T next = s - H / dH;
      s = lane::select(newton && lane::finite(next) && next >= T(0) && next <= T(1), next, s);
    }
  }
  return s;
}

/// Fraction at which a function fires in the sub-step (no_event if it does not); the
/// Hermite root in the lanes of `newton`, the secant root elsewhere.
/// Most functions fire in no lane in a given step: they cost one compare.
template <class T, class M>
PODIA_HD inline T fire_fraction(const T& g0, const T& g1, const T& m0, const T& m1, bool hermite,
                                const M& newton) {
  const auto fires = g1 > T(0);
  if (!lane::any(fires)) return T(no_event);
  const T s =
      lane::select(g0 >= T(0), T(0), crossing(lane::min(g0, T(0)), g1, m0, m1, hermite, newton && fires));
  return lane::select(fires, s, T(no_event));
}

/// The same with the Hermite root in every lane that fires (when `hermite`).
template <class T>
PODIA_HD inline T fire_fraction(const T& g0, const T& g1, const T& m0, const T& m1, bool hermite) {
  const auto fires = g1 > T(0);
  if (!lane::any(fires)) return T(no_event);
  return fire_fraction(g0, g1, m0, m1, hermite, fires);
}

/// Fraction at which a kink function K crosses zero in the sub-step, either way (no_event
/// where it does not): K oriented by its start side, K0 = 0 counting as the positive side as it
/// does in `kink_piece` (so a lane on a kink that moves to the negative side fires at 0 once,
/// and no piece ever changes without an event), then the Hermite root.
template <class T>
PODIA_HD inline T kink_fraction(const T& k0, const T& k1, const T& m0, const T& m1, bool hermite) {
  const T side = lane::select(k0 < T(0), T(1), T(-1));
  const auto fires = side * k1 > T(0);
  if (!lane::any(fires)) return T(no_event);
  const T s = crossing(lane::min(side * k0, T(0)), side * k1, side * m0, side * m1, hermite, fires);
  return lane::select(fires, s, T(no_event));
}

/// Event stage of a trial sub-step of length h ending in state s1 at time t1: each function's
/// firing fraction goes to the scratch, the scratch's start values are replaced by the end
/// values, and the earliest fraction per lane is returned (no_event where none fires).
/// The body's rates at s1 come out too (`rates1`): they share the feet's geometry, and give
/// the dense output its end slope and the next step its first stage.
/// `tilt1` is cos_sin(s1.beta). With `kinks`, the kink function K is located too (fracK).
template <class T, class Ter>
PODIA_HD inline T locate_events(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                const Body<T>& s1, const CosSin<T>& tilt1, const T& t1, const T& h,
                                bool hermite, const EventScratch<T>& ev, Body<T>& rates1,
                                bool kinks = false) {
  const T &cb = tilt1.cos, &sb = tilt1.sin;
  T earliest = T(no_event);
  FootLoad<T> sum{T(0), T(0), T(0), T(0)};
  T k = foot_index<T>(0, feet);
  for (int n = 0; n < feet; ++n, k = k + T(1)) {
    const FootGeometry<T> g = foot_geometry(s1.x, s1.y, cb, sb, k * p.spacing, f.gx[n], f.gy[n]);
    const T inv_l = T(1) / g.l;
    add_load(sum, foot_load(p, n, f, s1, g, inv_l));
    const FootEvents<T> e = foot_events(p, n, f, terrain, s1, g, inv_l, t1);
    const auto attached = f.att[n] > T(0.5);
    // Rates are meaningful for an attached foot's A and B only; elsewhere use the secant.
    const T fa = fire_fraction(ev.gA[n], e.A, h * ev.dA[n], h * e.dA, hermite, attached);
    const T fb = fire_fraction(ev.gB[n], e.B, h * ev.dB[n], h * e.dB, hermite);
    const T fc = fire_fraction(ev.gC[n], e.C, T(0), T(0), false);
    ev.fracA[n] = fa;
    ev.fracB[n] = fb;
    ev.fracC[n] = fc;
    earliest = lane::min(earliest, lane::min(fa, lane::min(fb, fc)));
    if (kinks) {
      const T fe = kink_fraction(ev.gKe[n], e.Ke, h * ev.dA[n], h * e.dA, hermite);
      const T kdl = h * f.mode[n] * (p.inv_rise + p.inv_fall);
      const T fp = kink_fraction(ev.gKp[n], e.Kp, kdl * ev.dA[n], kdl * e.dA, hermite);
      ev.fracKe[n] = fe;
      ev.fracKp[n] = fp;
      earliest = lane::min(earliest, lane::min(fe, fp));
    } else {
      ev.fracKe[n] = T(no_event);
      ev.fracKp[n] = T(no_event);
    }
    if (p.grip) {  // let go (secant roots, as touch)
      const T fd = fire_fraction(ev.gD[n], e.D, T(0), T(0), false);
      const T ff = fire_fraction(ev.gF[n], e.Fr, T(0), T(0), false);
      ev.fracD[n] = fd;
      ev.fracF[n] = ff;
      earliest = lane::min(earliest, lane::min(fd, ff));
      ev.gD[n] = e.D;
      ev.gF[n] = e.Fr;
    }
    ev.gA[n] = e.A;
    ev.gB[n] = e.B;
    ev.gC[n] = e.C;
    ev.dA[n] = e.dA;
    ev.dB[n] = e.dB;
    ev.gKe[n] = e.Ke;
    ev.gKp[n] = e.Kp;
  }
  rates1 = rates_from(p, s1, sum);
  return earliest;
}

/// The lowest body point's height above the terrain: min_n (P_n.y - y_t(P_n.x)).
template <class T, class Ter>
PODIA_HD inline T clearance(const LaneParams<T>& p, int feet, const Ter& terrain, const Body<T>& s) {
  T cb, sb;
  sincos(s.beta, sb, cb);
  T low = T(lane::scalar_t<T>(1e30));
  for (int n = 0; n < feet; ++n) {
    const T dn = foot_offset(n, feet, p);
    const T px = s.x + dn * cb, py = s.y + dn * sb;
    low = lane::min(low, py - terrain.height(px));
  }
  return low;
}

}  // namespace podia
