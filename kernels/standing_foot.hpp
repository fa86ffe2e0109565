#pragma once
// The standing foot (docs/model.md §7; the paper's Sec. II A): one vertical foot carrying mg, l = y,
//   mu l'' + c_d l' + k_p (l - l_o) = F_a - mg,   mu = mg / gamma,   F_a = F_max Phi(l),
// with length-triggered control: push once l <= l_min, pull once l >= l_max. In the pushing
// mode Phi = (l - l_min) / (l_c - l_min) on (l_min, l_c), (l - l_max) / (l_c - l_max) on
// (l_c, l_max); in the pulling mode Phi = -(l - l_min) / Delta on (l_min, l_min + Delta),
// -(l_max - l) / (L - Delta) on (l_min + Delta, l_max) (L = l_max - l_min, Delta = l_max - l_c);
// 0 elsewhere. At l_min the foot "cannot contract further": a hard stop (l = l_min, l' = max(l', 0)).
//
// Phi = 0 at both switch points, so at l_min the net force is k_p (l_o - l_min) - mg: a weight
// mg > k_p (l_o - l_min) never starts extending from rest. Near l_max the spring and the weight
// pull back while Phi falls to 0, so an overdamped foot (small mu) stalls short of l_max: only
// enough inertia carries it there.
//
// This is its own small integrator (not the lockstep kernel): classical RK4 with a fixed step,
// each event (l = l_max pushing, l = l_min pulling) and each kink of Phi (l = l_c pushing,
// l = l_min + Delta pulling) located inside the step by bisection on the sub-step length, so
// every sub-step integrates a smooth right-hand side.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kernels/foot.hpp"

namespace podia::standing {

template <class T>
struct Params {
  T mg = T(0.3), gamma = T(2), f_max = T(2);
  T l_min = T(1), l_max = T(2), l_o = T(1.5), l_c = T(1.9);
  T k_p = T(1), c_d = T(1);
  T mu() const { return mg / gamma; }
  T delta() const { return l_max - l_c; }
};

template <class T>
struct State {
  T t = 0, l = 1, v = 0;
  bool push = true;  ///< the mode: push (extending) or pull (contracting)
};

/// Phi(l) in the given mode (the active-force profile, signed: > 0 pushes).
/// The lattice foot's Phi (kernels/foot.hpp, `phi_lines`) at s = l - l_min pushing and
/// s = l_max - l pulling: the pieces above.
template <class T>
T phi(const Params<T>& p, T l, bool push) {
  const T D = p.delta(), L = p.l_max - p.l_min;
  const T s = push ? l - p.l_min : p.l_max - l;
  const T shape = phi_of(phi_lines(s, L, T(1) / (L - D), T(1) / D));
  return push ? shape : -shape;
}

/// l'' from the vertical equation.
template <class T>
T accel(const Params<T>& p, T l, T v, bool push) {
  return (p.f_max * phi(p, l, push) - p.c_d * v - p.k_p * (l - p.l_o) - p.mg) / p.mu();
}

/// One RK4 step of length h in a fixed mode (no events applied).
template <class T>
State<T> rk4(const Params<T>& p, const State<T>& s, T h) {
  const T l1 = s.v, v1 = accel(p, s.l, s.v, s.push);
  const T l2 = s.v + h / 2 * v1, v2 = accel(p, s.l + h / 2 * l1, s.v + h / 2 * v1, s.push);
  const T l3 = s.v + h / 2 * v2, v3 = accel(p, s.l + h / 2 * l2, s.v + h / 2 * v2, s.push);
  const T l4 = s.v + h * v3, v4 = accel(p, s.l + h * l3, s.v + h * v3, s.push);
  State<T> o = s;
  o.t = s.t + h;
  o.l = s.l + h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  o.v = s.v + h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
  return o;
}

/// The signed distances to the mode's event and kink; a crossing is a sign change.
template <class T>
void event_functions(const Params<T>& p, const State<T>& s, T g[2]) {
  if (s.push) {
    g[0] = s.l - p.l_max;  // reaching l_max: switch to pulling
    g[1] = s.l - p.l_c;    // the push profile's kink
  } else {
    g[0] = p.l_min - s.l;                // reaching l_min: switch to pushing (and the hard stop)
    g[1] = s.l - (p.l_min + p.delta());  // the pull profile's kink
  }
}

/// A switch of mode: when it happened and to which mode.
template <class T>
struct Switch {
  T t;
  bool to_push;
};

/// Integrates from `s` to t_end with step h; appends each mode switch to `switches` and, every
/// `sample_every` steps, the state to `trace` (when given). Returns the final state.
template <class T>
State<T> integrate(const Params<T>& p, State<T> s, T t_end, T h, std::vector<Switch<T>>& switches,
                   std::vector<State<T>>* trace = nullptr, int sample_every = 1) {
  long step = 0;
  if (trace) trace->push_back(s);
  const T tiny = T(8) * std::numeric_limits<T>::epsilon();
  // the sub-step length in (0, h] at which event function `which` first reaches zero
  auto locate = [&](const State<T>& from, T h_max, int which, bool rising) {
    T lo = 0, hi = h_max;
    for (int it = 0; it < 200 && hi - lo > tiny * std::max(T(1), from.t); ++it) {
      const T mid = (lo + hi) / 2;
      T gm[2];
      event_functions(p, rk4(p, from, mid), gm);
      if ((gm[which] >= 0) == rising)
        hi = mid;
      else
        lo = mid;
    }
    return hi;
  };
  while (s.t < t_end - h * T(1e-9)) {
    T left = std::min(h, t_end - s.t);
    while (left > tiny * std::max(T(1), s.t)) {
      const State<T> e = rk4(p, s, left);
      T g0[2], g1[2];
      event_functions(p, s, g0);
      event_functions(p, e, g1);
      const bool event = g0[0] < 0 && g1[0] >= 0;
      const bool kink = g0[1] != 0 && (g0[1] < 0) != (g1[1] < 0);
      if (!event && !kink) {
        s = e;
        if (s.l < p.l_min) {  // the hard stop while pushing (a weight too heavy to lift)
          s.l = p.l_min;
          s.v = std::max(s.v, T(0));
        }
        break;
      }
      // the kink first when both cross; an event before the kink then wins
      int which = kink ? 1 : 0;
      T at = locate(s, left, which, g0[which] < 0);
      if (which == 1 && g0[0] < 0) {
        T ga[2];
        event_functions(p, rk4(p, s, at), ga);
        if (ga[0] >= 0) {
          which = 0;
          at = locate(s, at, 0, true);
        }
      }
      s = rk4(p, s, at);
      left -= at;
      if (which == 0) {
        if (s.push) {
          s.l = p.l_max;  // on the switch point
          s.push = false;
          switches.push_back({s.t, false});
        } else {
          s.l = p.l_min;  // the hard stop: it cannot contract further
          s.v = std::max(s.v, T(0));
          s.push = true;
          switches.push_back({s.t, true});
        }
      } else {
        s.l = s.push ? p.l_c : p.l_min + p.delta();  // on the kink: the next sub-step is smooth
      }
    }
    ++step;
    if (trace && step % sample_every == 0) trace->push_back(s);
  }
  return s;
}

/// One extension (l_min to l_max, pushing) followed by a contraction (l_max to l_min, pulling).
template <class T>
struct Cycle {
  T start, extension, contraction;
};

/// The complete cycles in a list of switches from a start at l_min pushing at time t0.
template <class T>
std::vector<Cycle<T>> cycles(const std::vector<Switch<T>>& sw, T t0 = 0) {
  std::vector<Cycle<T>> out;
  T push_at = t0;
  for (std::size_t i = 0; i + 1 < sw.size(); ++i)
    if (!sw[i].to_push && sw[i + 1].to_push) {
      out.push_back({push_at, sw[i].t - push_at, sw[i + 1].t - sw[i].t});
      push_at = sw[i + 1].t;
    }
  return out;
}

}  // namespace podia::standing
