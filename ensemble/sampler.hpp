#pragma once
/// What a run's reducer is fed while `run_lanes` integrates it, for every backend: a sample
/// of the lanes that reached a sample time, and their attach / detach events. CPU batches
/// (lane vectors) and a CUDA thread (W = 1) use these same functions, so both hand their
/// reducers (analysis/run_totals.hpp) the same numbers.
///
/// A sample of lane k at its time t_k: x, y, beta, W, the clearance (min over body points of
/// the height above the terrain) and, inside the metric window only (the order parameter's),
/// the foot angles theta_n (kernels/foot_angle.hpp; a detached foot reports its swing angle
/// e Delta_theta), and the active power of the pushing and of the pulling feet and the share
/// of the feet attached and pulling (kernels/body.hpp's foot_load, split by mode).
#include <cstddef>

#include "analysis/run_totals.hpp"
#include "kernels/event_kind.hpp"
#include "kernels/events.hpp"
#include "kernels/foot_angle.hpp"
#include "kernels/state.hpp"
#include "kernels/trig.hpp"

namespace podia {

/// Samples the lanes `which` of a batch (state `L`, feet `f`), lane k at time t[k], and hands
/// each to `take(k, t, x, y, beta, W, theta, clearance, push_power, pull_power, pulling)` with
/// theta its N foot angles, written into `theta[k]` (room for N). `swing[k]`: lane k's
/// e Delta_theta. Outside the metric window the angles are not written and the powers and
/// the share are 0.
template <class T, class Ter, class Take>
PODIA_HD inline void sample_lanes(const LaneParams<T>& p, int feet, const Ter& terrain, const Lanes<T>& L,
                                  const Feet<T>& f, double metric_from, double metric_to, const double* t,
                                  const bool* which, const double* swing, const Strided<double>* theta,
                                  Take&& take) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  auto put = [](const T& v, S* a) {
    if constexpr (W == 1)
      a[0] = v;
    else
      v.store_aligned(a);
  };
  const Body<T>& s = L.body;
  alignas(64) S bx[W], by[W], bb[W], bw[W], clr[W], th[W], att[W], ppush[W], ppull[W], npull[W];
  put(s.x, bx);
  put(s.y, by);
  put(s.beta, bb);
  put(s.W, bw);
  put(clearance(p, feet, terrain, s), clr);
  bool angles = false;
  for (std::size_t k = 0; k < W; ++k)
    angles = angles || (which[k] && analysis::inside(t[k], metric_from, metric_to));
  if (angles) {  // foot angles feed only the order parameter, over the metric window
    T cbeta, sbeta;
    sincos(s.beta, sbeta, cbeta);
    T push = T(0), pull = T(0), pulling = T(0);
    for (int n = 0; n < feet; ++n) {
      put(foot_angle(p, feet, f, s, n, cbeta, sbeta), th);
      put(f.att[n], att);
      for (std::size_t k = 0; k < W; ++k)
        if (which[k]) theta[k][n] = att[k] > S(0.5) ? double(th[k]) : swing[k];
      // a detached foot's amplitude is 0: it adds no power
      const FootGeometry<T> g =
          foot_geometry(s.x, s.y, cbeta, sbeta, foot_offset(n, feet, p), f.gx[n], f.gy[n]);
      const T power = foot_load(p, n, f, s, g, T(1) / g.l).power;
      const auto pulls = f.mode[n] < T(0);
      push = push + lane::select(pulls, T(0), power);
      pull = pull + lane::select(pulls, power, T(0));
      pulling = pulling + lane::select(pulls && (f.att[n] > T(0.5)), T(1), T(0));
    }
    put(push, ppush);
    put(pull, ppull);
    put(pulling / T(S(feet)), npull);
  } else {
    for (std::size_t k = 0; k < W; ++k) ppush[k] = ppull[k] = npull[k] = S(0);
  }
  for (std::size_t k = 0; k < W; ++k)
    if (which[k])
      take(k, t[k], double(bx[k]), double(by[k]), double(bb[k]), double(bw[k]),
           Strided<const double>{theta[k].p, theta[k].stride}, double(clr[k]), double(ppush[k]),
           double(ppull[k]), double(npull[k]));
}

/// The observer `run_lanes` gets: forwards each lane's attach, detach, let-go (adhesion,
/// friction) and capped-step events to `to(k, t, foot, kind)` (the reducers read no other kind from the
/// kernel).
template <class T, class To>
struct LaneEvents {
  To to;
  template <class M>
  PODIA_HD void on_event(const M& m, int foot, EventKind kind, const T& t) {
    if (kind != EventKind::attach && kind != EventKind::detach && kind != EventKind::adhesion &&
        kind != EventKind::friction && kind != EventKind::capped)
      return;
    if (!lane::any(m)) return;
    using S = lane::scalar_t<T>;
    constexpr std::size_t W = lane::width<T>;
    alignas(64) S fired[W], when[W];
    if constexpr (W == 1) {
      fired[0] = m ? S(1) : S(0);
      when[0] = t;
    } else {
      lane::select(m, T(1), T(0)).store_aligned(fired);
      t.store_aligned(when);
    }
    for (std::size_t k = 0; k < W; ++k)
      if (fired[k] != S(0)) to(k, double(when[k]), foot, kind);
  }
};

}  // namespace podia
