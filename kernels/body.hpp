#pragma once
/// Equations of motion of the rigid body (docs/model.md §1), in vector form:
///
///   mu x''   = -c_x x'    + sum_n F_n v_n.x / l_n - mg sin alpha
///   mu y''   = -c_y y'    + sum_n F_n v_n.y / l_n - mg cos alpha
///   I beta'' = -c_b beta' + sum_n (P_n - (x, y)) x (F_n v_n / l_n)
///   W'       = sum_n F_a,n dl_n/dt,   dl_n/dt = v_n . dP_n/dt / l_n   (active work, §4)
///
/// in the substrate's frame (incline alpha; alpha = 0: mg_x = 0, mg_y = mg, the level model),
/// with dP_n/dt = (x' - d_n sin beta beta', y' + d_n cos beta beta'). A detached foot
/// (foot_att = 0) adds nothing. The point mass (I = 0) has inv_I = 0: its tilt stays frozen.
#include "kernels/exponential.hpp"
#include "kernels/foot.hpp"
#include "kernels/state.hpp"
#include "kernels/trig.hpp"

namespace podia {

/// What one foot adds to the body's equations: force, torque about (x, y), active power.
template <class T>
struct FootLoad {
  T fx, fy, torque, power;
};

/// Foot n's load, from its geometry g (a FootGeometry or a FootPose) and 1 / l_n.
template <class T, class G>
PODIA_HDI inline FootLoad<T> foot_load(const LaneParams<T>& p, int n, const Feet<T>& f, const Body<T>& s,
                                       const G& g, const T& inv_l) {
  const T fa = f.amp[n] * held_profile(g.l, f.mode[n], f.seg[n], p);
  const T force_over_l = lane::fnma(f.akp[n], g.l - p.l_o, fa) * inv_l;
  const T dpx = lane::fnma(g.oy, s.w, s.vx), dpy = lane::fma(g.ox, s.w, s.vy);
  return {force_over_l * g.vx, force_over_l * g.vy, force_over_l * lane::fms(g.ox, g.vy, g.oy * g.vx),
          fa * lane::fma(g.vx, dpx, g.vy * dpy) * inv_l};
}

/// The body's rates from the summed loads.
template <class T>
PODIA_HDI inline Body<T> rates_from(const LaneParams<T>& p, const Body<T>& s, const FootLoad<T>& sum) {
  return {s.vx,
          s.vy,
          s.w,
          (lane::fnma(p.cx, s.vx, sum.fx) - p.mg_x) * p.inv_mu,
          (lane::fnma(p.cy, s.vy, sum.fy) - p.mg_y) * p.inv_mu,
          lane::fnma(p.cb, s.w, sum.torque) * p.inv_I,
          sum.power};
}

template <class T>
PODIA_HDI inline void add_load(FootLoad<T>& sum, const FootLoad<T>& l) {
  sum.fx = sum.fx + l.fx;
  sum.fy = sum.fy + l.fy;
  sum.torque = sum.torque + l.torque;
  sum.power = sum.power + l.power;
}

/// The time derivative of the body state, summed over the feet. Always inlined: rk4 is its
/// one caller, and GCC 12's heuristics inline it there in some builds and not in others; the
/// inlined stages measured 13-17% faster in double (BENCHMARKS.md).
/// `tilt` is cos_sin(s.beta).
template <class T>
PODIA_HDI inline Body<T> body_rates(const LaneParams<T>& p, int feet, const Feet<T>& f, const Body<T>& s,
                                    const CosSin<T>& tilt) {
  const T &cb = tilt.cos, &sb = tilt.sin;
  FootLoad<T> sum{T(0), T(0), T(0), T(0)};
  for (int n0 = 0; n0 < feet; n0 += foot_block) {
    FootPose<T> g[foot_block];
    T inv_l[foot_block];
    const int m = foot_geometry_block(p, feet, f.gx, f.gy, s.x, s.y, cb, sb, n0, g, inv_l);
    for (int j = 0; j < m; ++j) add_load(sum, foot_load(p, n0 + j, f, s, g[j], inv_l[j]));
  }
  return rates_from(p, s, sum);
}

template <class T>
PODIA_HDI inline Body<T> body_rates(const LaneParams<T>& p, int feet, const Feet<T>& f, const Body<T>& s) {
  return body_rates(p, feet, f, s, cos_sin(s.beta));
}

/// s + h k, component by component.
template <class T>
PODIA_HDI inline Body<T> advance(const Body<T>& s, const T& h, const Body<T>& k) {
  return {lane::fma(h, k.x, s.x),   lane::fma(h, k.y, s.y),   lane::fma(h, k.beta, s.beta),
          lane::fma(h, k.vx, s.vx), lane::fma(h, k.vy, s.vy), lane::fma(h, k.w, s.w),
          lane::fma(h, k.W, s.W)};
}

/// One classical RK4 step of length h (per lane) with the feet held fixed; the rates at its
/// start go to *rates_at_start when asked for (dense output, `hermite_state`).
/// `rates_at_start`, when given, are the rates at s already known (they are not recomputed).
/// `end_tilt`, when given, receives cos_sin of the result's tilt (for the pass that follows).
///
/// A state's tilt rate is its own w (`rates_from`), so every stage's tilt, and the result's,
/// is known one stage before that stage's rates are. Each sincos is therefore taken a stage
/// early, where it overlaps the previous stage's foot loop instead of heading its own stage's
/// chain (sincos -> feet -> rates -> next state). The operations are the same: the same bits.
template <class T>
PODIA_HDI inline Body<T> rk4(const LaneParams<T>& p, int feet, const Feet<T>& f, const Body<T>& s, const T& h,
                             Body<T>* rates_at_start = nullptr, bool known = false,
                             CosSin<T>* end_tilt = nullptr) {
  using S = lane::scalar_t<T>;
  const T half = h * T(S(0.5));
  const T h6 = h * T(S(1.0 / 6.0));
  auto comb = [&](const T& y, const T& a, const T& b, const T& c, const T& d) {
    return lane::fma(h6, lane::fma(T(2), b + c, a) + d, y);
  };
  const T w1 = known ? rates_at_start->beta : s.w;  // k1.beta
  const CosSin<T> tilt2 = cos_sin(lane::fma(half, w1, s.beta));
  const Body<T> k1 = known ? *rates_at_start : body_rates(p, feet, f, s);
  if (rates_at_start) *rates_at_start = k1;
  const Body<T> s2 = advance(s, half, k1);
  const CosSin<T> tilt3 = cos_sin(lane::fma(half, s2.w, s.beta));
  const Body<T> k2 = body_rates(p, feet, f, s2, tilt2);
  const Body<T> s3 = advance(s, half, k2);
  const CosSin<T> tilt4 = cos_sin(lane::fma(h, s3.w, s.beta));
  const Body<T> k3 = body_rates(p, feet, f, s3, tilt3);
  const Body<T> s4 = advance(s, h, k3);
  if (end_tilt) *end_tilt = cos_sin(comb(s.beta, k1.beta, k2.beta, k3.beta, s4.w));
  const Body<T> k4 = body_rates(p, feet, f, s4, tilt4);
  return {comb(s.x, k1.x, k2.x, k3.x, k4.x),
          comb(s.y, k1.y, k2.y, k3.y, k4.y),
          comb(s.beta, k1.beta, k2.beta, k3.beta, k4.beta),
          comb(s.vx, k1.vx, k2.vx, k3.vx, k4.vx),
          comb(s.vy, k1.vy, k2.vy, k3.vy, k4.vy),
          comb(s.w, k1.w, k2.w, k3.w, k4.w),
          comb(s.W, k1.W, k2.W, k3.W, k4.W)};
}

// ---- ETDRK4: the linear damping integrated exactly (docs/model.md "Scheme") -------------
//
// Each pair (q, v) = (x, vx), (y, vy), (beta, w) is u' = A u + N(u) with A = [[0, 1], [0, -lambda]]
// (lambda = c_x / mu, c_y / mu, c_b / I; 0 for the point mass's tilt) and N = (0, g), g the
// force (torque) over mu (I) without the damping; W has A = 0. With z = -lambda h, a function
// of hA is phi_k(hA) = [[1/k!, h phi_{k+1}(z)], [0, phi_k(z)]], so Cox and Matthews' ETDRK4
//   a = phi0(hA/2) u + (h/2) phi1(hA/2) N(u),  b = phi0(hA/2) u + (h/2) phi1(hA/2) N(a),
//   c = phi0(hA/2) a + (h/2) phi1(hA/2) (2 N(b) - N(u)),
//   u1 = phi0(hA) u + h [(phi1 - 3 phi2 + 4 phi3) N(u) + 2 (phi2 - 2 phi3) (N(a) + N(b))
//                        + (4 phi3 - phi2) N(c)]   (phi_k at hA)
// needs phi_0 .. phi_4 at z and phi_0 .. phi_2 at z / 2, per lane (`EtdBlock`). It is exact
// when g is constant (v relaxes to g / lambda with any lambda h), and its stages stay bounded
// for every lambda h >= 0: the damping no longer limits the step.

/// The body's loads summed over the feet at state s (`body_rates` without the rates).
template <class T>
PODIA_HDI inline FootLoad<T> body_loads(const LaneParams<T>& p, int feet, const Feet<T>& f, const Body<T>& s,
                                        const CosSin<T>& tilt) {
  FootLoad<T> sum{T(0), T(0), T(0), T(0)};
  for (int n0 = 0; n0 < feet; n0 += foot_block) {
    FootPose<T> g[foot_block];
    T inv_l[foot_block];
    const int m = foot_geometry_block(p, feet, f.gx, f.gy, s.x, s.y, tilt.cos, tilt.sin, n0, g, inv_l);
    for (int j = 0; j < m; ++j) add_load(sum, foot_load(p, n0 + j, f, s, g[j], inv_l[j]));
  }
  return sum;
}

/// The damping rates lambda of the three pairs: c_x / mu, c_y / mu, c_b / I (0 when inv_I = 0).
template <class T>
struct Damping {
  T x, y, b;
};

template <class T>
PODIA_HDI inline Damping<T> damping_of(const LaneParams<T>& p) {
  return {p.cx * p.inv_mu, p.cy * p.inv_mu, p.cb * p.inv_I};
}

/// The undamped rates g of the velocities (and the power), from the full rates k at state s:
/// g = k.v + lambda v. Only vx, vy, w and W of the result are meaningful.
template <class T>
PODIA_HDI inline Body<T> forcing_of_rates(const Damping<T>& d, const Body<T>& s, const Body<T>& k) {
  return {T(0), T(0), T(0), lane::fma(d.x, s.vx, k.vx), lane::fma(d.y, s.vy, k.vy), lane::fma(d.b, s.w, k.w),
          k.W};
}

/// The same from the summed loads: `rates_from` at s with its velocities zeroed, so every
/// term of the rates but the damping (gravity) is in it.
template <class T>
PODIA_HDI inline Body<T> forcing_from(const LaneParams<T>& p, const Body<T>& s, const FootLoad<T>& sum) {
  Body<T> z = s;
  z.vx = T(0);
  z.vy = T(0);
  z.w = T(0);
  return rates_from(p, z, sum);
}

/// ETDRK4's coefficients for one pair over a step of length h (per lane), lambda given.
template <class T>
struct EtdBlock {
  T e2, hv2, hg2;  ///< half step: e^{z/2}, (h/2) phi1(z/2), (h/2)^2 phi2(z/2)
  T e, hv;         ///< full step: e^z, h phi1(z)
  T vu, vab, vc;   ///< h (phi1 - 3 phi2 + 4 phi3), 2 h (phi2 - 2 phi3), h (4 phi3 - phi2)
  T qu, qab, qc;   ///< the same one index up, times h^2 (the position's weights)
};

template <class T>
PODIA_HD inline EtdBlock<T> etd_block(const T& lambda, const T& h) {
  using S = lane::scalar_t<T>;
  const T half = h * T(S(0.5));
  const T z = -(lambda * h);
  const Phis<T> f = phis(z), g = phis(z * T(S(0.5)));
  const T h2 = h * h;
  EtdBlock<T> b;
  b.e2 = g.p0;
  b.hv2 = half * g.p1;
  b.hg2 = (half * half) * g.p2;
  b.e = f.p0;
  b.hv = h * f.p1;
  b.vu = h * (lane::fma(T(4), f.p3, f.p1) - T(3) * f.p2);
  b.vab = h * (T(2) * lane::fnma(T(2), f.p3, f.p2));
  b.vc = h * lane::fms(T(4), f.p3, f.p2);
  b.qu = h2 * (lane::fma(T(4), f.p4, f.p2) - T(3) * f.p3);
  b.qab = h2 * (T(2) * lane::fnma(T(2), f.p4, f.p3));
  b.qc = h2 * lane::fms(T(4), f.p4, f.p3);
  return b;
}

/// The coefficients of the three pairs for one step length.
template <class T>
struct EtdCoeffs {
  EtdBlock<T> x, y, b;
};

template <class T>
PODIA_HD inline EtdCoeffs<T> etd_coeffs(const LaneParams<T>& p, const T& h) {
  const Damping<T> d = damping_of(p);
  return {etd_block(d.x, h), etd_block(d.y, h), etd_block(d.b, h)};
}

/// phi0(hA/2) (q, v) + (h/2) phi1(hA/2) (0, g) for one pair.
template <class T>
PODIA_HDI inline void etd_half(const EtdBlock<T>& c, const T& q, const T& v, const T& g, T& q1, T& v1) {
  q1 = lane::fma(c.hg2, g, lane::fma(c.hv2, v, q));
  v1 = lane::fma(c.hv2, g, c.e2 * v);
}

/// One ETDRK4 step of length h (per lane) with the feet held fixed, its coefficients `c`
/// (`etd_coeffs(p, h)`); the arguments are rk4's. The first stage's g comes from the rates at
/// s (`forcing_of_rates`), known or computed, so a lane's bits do not depend on which.
template <class T>
PODIA_HDI inline Body<T> etd4(const LaneParams<T>& p, int feet, const Feet<T>& f, const Body<T>& s,
                              const T& h, const EtdCoeffs<T>& c, Body<T>* rates_at_start = nullptr,
                              bool known = false, CosSin<T>* end_tilt = nullptr) {
  using S = lane::scalar_t<T>;
  const Damping<T> d = damping_of(p);
  const Body<T> k1 = known ? *rates_at_start : rates_from(p, s, body_loads(p, feet, f, s, cos_sin(s.beta)));
  if (rates_at_start) *rates_at_start = k1;
  const Body<T> gu = forcing_of_rates(d, s, k1);
  const T h2 = h * T(S(0.5));
  auto half_stage = [&](const Body<T>& from, const Body<T>& g) {
    Body<T> r;
    etd_half(c.x, from.x, from.vx, g.vx, r.x, r.vx);
    etd_half(c.y, from.y, from.vy, g.vy, r.y, r.vy);
    etd_half(c.b, from.beta, from.w, g.w, r.beta, r.w);
    r.W = lane::fma(h2, g.W, from.W);
    return r;
  };
  auto forcing = [&](const Body<T>& st) {
    return forcing_from(p, st, body_loads(p, feet, f, st, cos_sin(st.beta)));
  };
  const Body<T> a = half_stage(s, gu);
  const Body<T> ga = forcing(a);
  const Body<T> b = half_stage(s, ga);
  const Body<T> gb = forcing(b);
  Body<T> gcin;
  gcin.vx = lane::fms(T(2), gb.vx, gu.vx);
  gcin.vy = lane::fms(T(2), gb.vy, gu.vy);
  gcin.w = lane::fms(T(2), gb.w, gu.w);
  gcin.W = lane::fms(T(2), gb.W, gu.W);
  const Body<T> cs = half_stage(a, gcin);
  const Body<T> gc = forcing(cs);
  auto fin = [&](const EtdBlock<T>& k, const T& q, const T& v, const T& g1, const T& g2, const T& g3,
                 const T& g4, T& q1, T& v1) {
    const T g23 = g2 + g3;
    q1 = lane::fma(k.qc, g4, lane::fma(k.qab, g23, lane::fma(k.qu, g1, lane::fma(k.hv, v, q))));
    v1 = lane::fma(k.vc, g4, lane::fma(k.vab, g23, lane::fma(k.vu, g1, k.e * v)));
  };
  Body<T> r;
  fin(c.x, s.x, s.vx, gu.vx, ga.vx, gb.vx, gc.vx, r.x, r.vx);
  fin(c.y, s.y, s.vy, gu.vy, ga.vy, gb.vy, gc.vy, r.y, r.vy);
  fin(c.b, s.beta, s.w, gu.w, ga.w, gb.w, gc.w, r.beta, r.w);
  const T h6 = h * T(S(1.0 / 6.0));
  r.W = lane::fma(h6, lane::fma(T(2), ga.W + gb.W, gu.W) + gc.W, s.W);
  if (end_tilt) *end_tilt = cos_sin(r.beta);
  return r;
}

/// The state at fraction u of a step of length h from its two ends and their rates: the cubic
/// Hermite interpolant, componentwise (error O(h^4)). It stands in for a second RK4 from the
/// start to a located event, at the cost of one rate evaluation at the step's end.
template <class T>
PODIA_HDI inline Body<T> hermite_state(const Body<T>& y0, const Body<T>& k0, const Body<T>& y1,
                                       const Body<T>& k1, const T& h, const T& u) {
  const T u2 = u * u, u3 = u2 * u;
  const T h00 = T(2) * u3 - T(3) * u2 + T(1), h01 = T(3) * u2 - T(2) * u3;
  const T h10 = (u3 - T(2) * u2 + u) * h, h11 = (u3 - u2) * h;
  auto mix = [&](const T& a, const T& da, const T& b, const T& db) {
    return lane::fma(h00, a, lane::fma(h10, da, lane::fma(h01, b, h11 * db)));
  };
  return {mix(y0.x, k0.x, y1.x, k1.x),
          mix(y0.y, k0.y, y1.y, k1.y),
          mix(y0.beta, k0.beta, y1.beta, k1.beta),
          mix(y0.vx, k0.vx, y1.vx, k1.vx),
          mix(y0.vy, k0.vy, y1.vy, k1.vy),
          mix(y0.w, k0.w, y1.w, k1.w),
          mix(y0.W, k0.W, y1.W, k1.W)};
}

/// Keep `a` where m holds, `b` elsewhere.
template <class T, class M>
PODIA_HDI inline Body<T> select_body(const M& m, const Body<T>& a, const Body<T>& b) {
  return {lane::select(m, a.x, b.x),   lane::select(m, a.y, b.y),   lane::select(m, a.beta, b.beta),
          lane::select(m, a.vx, b.vx), lane::select(m, a.vy, b.vy), lane::select(m, a.w, b.w),
          lane::select(m, a.W, b.W)};
}

}  // namespace podia
