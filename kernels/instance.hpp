#pragma once
/// One sea star's whole state in plain doubles (initial states, output, packing into lanes),
/// and the initial state of docs/model.md §2: body at rest at (0, y_t(0) + y0) tilted beta0, each
/// foot planted where the ray from its body point along its initial angle theta_n(0) meets the
/// terrain; a foot whose ray meets no terrain within l_max starts detached, in recovery.
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <variant>
#include <vector>

#include "kernels/control.hpp"
#include "kernels/params.hpp"
#include "kernels/state.hpp"
#include "kernels/terrain.hpp"

namespace podia {

struct Instance {
  Body<double> body{};
  double t = 0.0, alive = 1.0, fail = 0.0, fail_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> gx, gy, mode, att, ready, fmax;  ///< (feet)
};

/// The initial state of one instance (docs/model.md §2 [choice]).
inline Instance initial_instance(const Model& m, const Terrain& terrain, double y0, double beta0,
                                 std::span<const double> theta0, std::span<const double> fmax) {
  const int N = m.feet;
  if (int(theta0.size()) != N || int(fmax.size()) != N)
    throw std::invalid_argument("initial_instance: theta0 and fmax need one value per foot");
  Instance s;
  const double y_base = std::visit([](const auto& t) { return t.height(0.0); }, terrain);
  s.body = {0.0, y_base + y0, m.spacing == 0.0 ? 0.0 : beta0, 0.0, 0.0, 0.0, 0.0};
  for (auto* v : {&s.gx, &s.gy, &s.mode, &s.att, &s.ready, &s.fmax}) v->assign(std::size_t(N), 0.0);
  for (int n = 0; n < N; ++n) {
    const double px = s.body.x + m.offset(n) * std::cos(s.body.beta);
    const double py = s.body.y + m.offset(n) * std::sin(s.body.beta);
    const double ux = std::sin(theta0[n]), uy = -std::cos(theta0[n]);
    const double reach = std::visit([&](const auto& t) { return t.ray(px, py, ux, uy, m.l_max); }, terrain);
    const bool lands = std::isfinite(reach) && reach <= m.l_max;
    const double s_use = lands ? reach : m.l_max;
    s.gx[n] = px + s_use * ux;
    s.gy[n] = py + s_use * uy;
    s.att[n] = lands ? 1.0 : 0.0;
    s.ready[n] = lands ? 0.0 : m.tau;
    s.mode[n] = m.direction * (px - s.gx[n]) < 0.0 ? -1.0 : 1.0;  // the control law
    s.fmax[n] = fmax[n];
  }
  return s;
}

namespace lane {
/// Lane i of a lane vector, and setting it (packing only; never in a hot loop).
template <class T>
inline scalar_t<T> get(const T& v, std::size_t i) {
  if constexpr (width<T> == 1) {
    (void)i;
    return v;
  } else {
    alignas(64) scalar_t<T> a[width<T>];
    v.store_aligned(a);
    return a[i];
  }
}
template <class T>
inline void set(T& v, std::size_t i, double x) {
  if constexpr (width<T> == 1) {
    (void)i;
    v = scalar_t<T>(x);
  } else {
    alignas(64) scalar_t<T> a[width<T>];
    v.store_aligned(a);
    a[i] = scalar_t<T>(x);
    v = T::load_aligned(a);
  }
}
}  // namespace lane

/// Copies instance `s` into lane i of a run's SoA state: `L` and the foot view `f` (`feet`
/// feet). The one packing for every backend: a CPU batch (lane vectors, stride 1) and a GPU
/// thread's column (T = double, i = 0, stride the block's instance count).
template <class T>
inline void pack(Lanes<T>& L, const Feet<T>& f, int feet, std::size_t i, const Instance& s) {
  lane::set(L.body.x, i, s.body.x);
  lane::set(L.body.y, i, s.body.y);
  lane::set(L.body.beta, i, s.body.beta);
  lane::set(L.body.vx, i, s.body.vx);
  lane::set(L.body.vy, i, s.body.vy);
  lane::set(L.body.w, i, s.body.w);
  lane::set(L.body.W, i, s.body.W);
  lane::set(L.t, i, s.t);
  lane::set(L.alive, i, s.alive);
  lane::set(L.fail, i, s.fail);
  lane::set(L.fail_time, i, s.fail_time);
  for (int n = 0; n < feet; ++n) {
    lane::set(f.gx[n], i, s.gx[n]);
    lane::set(f.gy[n], i, s.gy[n]);
    lane::set(f.mode[n], i, s.mode[n]);
    lane::set(f.att[n], i, s.att[n]);
    lane::set(f.ready[n], i, s.ready[n]);
    lane::set(f.fmax[n], i, s.fmax[n]);
  }
}

/// Copies lane i of a run's SoA state out into `s` (whose foot arrays are resized as needed).
template <class T>
inline void unpack(const Lanes<T>& L, const Feet<T>& f, int feet, std::size_t i, Instance& s) {
  s.body = {double(lane::get(L.body.x, i)),    double(lane::get(L.body.y, i)),
            double(lane::get(L.body.beta, i)), double(lane::get(L.body.vx, i)),
            double(lane::get(L.body.vy, i)),   double(lane::get(L.body.w, i)),
            double(lane::get(L.body.W, i))};
  s.t = lane::get(L.t, i);
  s.alive = lane::get(L.alive, i);
  s.fail = lane::get(L.fail, i);
  s.fail_time = lane::get(L.fail_time, i);
  for (auto* v : {&s.gx, &s.gy, &s.mode, &s.att, &s.ready, &s.fmax}) v->resize(std::size_t(feet));
  for (int n = 0; n < feet; ++n) {
    s.gx[n] = lane::get(f.gx[n], i);
    s.gy[n] = lane::get(f.gy[n], i);
    s.mode[n] = lane::get(f.mode[n], i);
    s.att[n] = lane::get(f.att[n], i);
    s.ready[n] = lane::get(f.ready[n], i);
    s.fmax[n] = lane::get(f.fmax[n], i);
  }
}

/// Copies instance `s` into lane i of a batch.
template <class T>
inline void pack(BatchStorage<T>& b, std::size_t i, const Instance& s) {
  pack(b.lanes, b.view(), b.feet, i, s);
}

/// Copies lane i of a batch out into `s` (whose foot arrays are resized as needed).
template <class T>
inline void unpack(const BatchStorage<T>& b, std::size_t i, Instance& s) {
  // view() hands out the arrays' pointers; unpack only reads through them
  unpack(b.lanes, const_cast<BatchStorage<T>&>(b).view(), b.feet, i, s);
}

}  // namespace podia
