#pragma once
/// Hierarchical control (docs/model.md §1): one global direction e, each foot deciding alone.
///
///   attached, l_n <= l_max:  pull when e sin theta_n > 0 (foot ahead), push when < 0
///   l_n > l_max:             detach; after tau, reattach where the ray from P_n along
///                            (e sin Delta_theta, -cos Delta_theta) first meets the terrain
///                            within l_max; until it does, the foot stays detached (no force)
///   a body point on the terrain: the run fails (clause b) and the lane freezes
///   tension > adhesion, or compressed with tangential > mu normal: the foot lets go (as at
///                            l_max: a recovery stroke, then the swing ray; it is no step), and
///                            with a finite limit a foot plants only where it would hold
///
/// `apply_events` carries out the events whose masks fire at the lane's current state and
/// reports each to the observer as (lanes, foot, kind, time).
#include "kernels/event_kind.hpp"
#include "kernels/events.hpp"

namespace podia {

/// An observer that ignores everything (the kernel alone, benchmarks).
struct NoObserver {
  template <class M, class T>
  PODIA_HD void on_event(const M&, int, EventKind, const T&) {}
};

/// The control law's mode for a foot with v = P - G: -1 (pull) when e sin theta > 0, else +1 (push).
template <class T>
PODIA_HD inline T mode_by_law(const LaneParams<T>& p, const T& vx) {
  return lane::select(p.e * vx < T(0), T(-1), T(1));
}

/// Plants foot n where the swing ray from its body point lands, in the lanes of `want` whose
/// ray lands within l_max; those lanes become attached in the mode the law gives.
template <class T, class M, class Ter, class Obs>
PODIA_HD inline void try_attach(const LaneParams<T>& p, int n, const Feet<T>& f, const Ter& terrain,
                                const FootGeometry<T>& g, const M& want, const T& t, Obs& obs) {
  using S = lane::scalar_t<T>;
  const T ux = p.e * p.sin_dtheta, uy = -p.cos_dtheta;
  const T s = swing_ray(p, terrain, g.px, g.py);
  auto lands = want && lane::finite(s) && (s <= p.l_max + T(S(1e-9)));
  if (p.grip) lands = lands && (landing_hold(p, f.fmax[n], s) >= grip_tol<T>());
  if (!lane::any(lands)) return;
  const T gx = g.px + s * ux, gy = g.py + s * uy;
  f.gx[n] = lane::select(lands, gx, f.gx[n]);
  f.gy[n] = lane::select(lands, gy, f.gy[n]);
  f.att[n] = lane::select(lands, T(1), f.att[n]);
  const T old_mode = f.mode[n];
  f.mode[n] = lane::select(lands, mode_by_law(p, g.px - gx), old_mode);
  obs.on_event(lands, n, EventKind::attach, t);
  const auto changed = lands && (f.mode[n] != old_mode);
  obs.on_event(changed && (f.mode[n] > T(0)), n, EventKind::push, t);
  obs.on_event(changed && (f.mode[n] < T(0)), n, EventKind::pull, t);
}

/// Applies foot n's fired events: masks fireA (detach / reattach), fireB (switch), fireC (touch),
/// fireD and fireF (let go by adhesion and by friction).
template <class T, class M, class Ter, class Obs>
PODIA_HDI inline void apply_foot_events(const LaneParams<T>& p, int n, int feet, const Feet<T>& f,
                                        const Ter& terrain, Lanes<T>& lanes, const T& cb, const T& sb,
                                        M fireA, M fireB, M fireC, M fireD, M fireF, Obs& obs) {
  using S = lane::scalar_t<T>;
  const T& t = lanes.t;
  const auto alive = lanes.alive > T(0.5);
  fireA = fireA && alive;
  fireB = fireB && alive;
  fireC = fireC && alive;
  fireD = fireD && alive;
  fireF = fireF && alive;
  if (!lane::any(fireA || fireB || fireC || fireD || fireF)) return;
  const T dn = foot_offset(n, feet, p);
  const FootGeometry<T> g = foot_geometry(lanes.body.x, lanes.body.y, cb, sb, dn, f.gx[n], f.gy[n]);
  // touch: the run fails here
  if (lane::any(fireC)) {
    const auto first = fireC && (lanes.fail == T(0));
    lanes.fail = lane::select(first, T(S(fail_touch)), lanes.fail);
    lanes.fail_time = lane::select(first, t, lanes.fail_time);
    lanes.alive = lane::select(fireC, T(0), lanes.alive);
    obs.on_event(fireC, n, EventKind::touch, t);
  }
  const auto attached = f.att[n] > T(0.5);
  // detach (recovery stroke starts)
  const auto detach = fireA && attached && !fireC;
  if (lane::any(detach)) {
    f.att[n] = lane::select(detach, T(0), f.att[n]);
    f.ready[n] = lane::select(detach, t + p.tau, f.ready[n]);
    obs.on_event(detach, n, EventKind::detach, t);
  }
  // let go: the load passed the adhesion or the friction limit (a recovery stroke starts)
  const auto unstuck = fireD && attached && !detach && !fireC;
  const auto slipped = fireF && attached && !detach && !unstuck && !fireC;
  const auto let_go = unstuck || slipped;
  if (lane::any(let_go)) {
    f.att[n] = lane::select(let_go, T(0), f.att[n]);
    f.ready[n] = lane::select(let_go, t + p.tau, f.ready[n]);
    obs.on_event(unstuck, n, EventKind::adhesion, t);
    obs.on_event(slipped, n, EventKind::friction, t);
  }
  // switch push <-> pull
  const auto flip = fireB && attached && !detach && !let_go && !fireC;
  if (lane::any(flip)) {
    f.mode[n] = lane::select(flip, -f.mode[n], f.mode[n]);
    obs.on_event(flip && (f.mode[n] > T(0)), n, EventKind::push, t);
    obs.on_event(flip && (f.mode[n] < T(0)), n, EventKind::pull, t);
  }
  // reattach: a detached foot whose event fired, or one that just let go with tau = 0
  const auto ready = t + T(S(1e-9)) >= f.ready[n];
  const auto want = !fireC && ready && ((fireA && !attached) || ((detach || let_go) && p.tau <= T(0)));
  if (lane::any(want)) try_attach(p, n, f, terrain, g, want, t, obs);
  foot_amplitudes(p, n, f);
}

/// The same without grip events (fireD, fireF none).
template <class T, class M, class Ter, class Obs>
PODIA_HDI inline void apply_foot_events(const LaneParams<T>& p, int n, int feet, const Feet<T>& f,
                                        const Ter& terrain, Lanes<T>& lanes, const T& cb, const T& sb,
                                        M fireA, M fireB, M fireC, Obs& obs) {
  const M none = fireA && !fireA;
  apply_foot_events(p, n, feet, f, terrain, lanes, cb, sb, fireA, fireB, fireC, none, none, obs);
}

}  // namespace podia
