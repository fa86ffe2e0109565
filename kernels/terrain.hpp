#pragma once
/// Terrain profiles (docs/model.md §1 "Terrain"). A profile is a small type with two members,
/// each a template over the lane type:
///
///   T height(x)                        terrain height y_t(x) under the point x
///   T ray(px, py, ux, uy, reach)       distance s >= 0 along the unit ray P + s u (u pointing
///                                      down, uy < 0) to its first contact with the terrain;
///                                      a value > reach means "no contact within reach"
///
/// Adding a profile is adding one such type and one entry in `Terrain` below.
///   flat:   y_t = 0
///   wavy:   y_t = a sin(2 pi x / lambda)
///   stairs: y_t = h floor(x / w)   (treads; the risers at x = k w are vertical walls)
///   profile: piecewise linear through a table (x_i, y_i), level beyond its ends (a file's,
///            or a seeded rough ground's: config/run_config.cpp); CPU only
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "kernels/lane.hpp"
#include "kernels/trig.hpp"

namespace podia {

struct FlatTerrain {
  template <class T>
  PODIA_HD T height(const T&) const {
    return T(0);
  }

  template <class T>
  PODIA_HD T ray(const T&, const T& py, const T&, const T& uy, const T& reach) const {
    // py + s uy = 0; a ray that does not point down never lands.
    const auto down = uy < T(0);
    return lane::select(down, py / lane::select(down, -uy, T(1)), reach + T(1));
  }
};

struct WavyTerrain {
  double amplitude = 0.2;   ///< a
  double wavelength = 1.0;  ///< lambda

  template <class T>
  PODIA_HD T height(const T& x) const {
    using S = lane::scalar_t<T>;
    return T(S(amplitude)) * podia::sin(x * T(S(2 * std::numbers::pi / wavelength)));
  }

  /// First root of f(s) = py + s uy - a sin(k (px + s ux)). Conservative advancement
  /// s += f / M, with M >= |f'| = |uy| + a k |ux|, never passes the first root; once f is
  /// small a lane stops advancing (its result cannot depend on its neighbours) and three
  /// Newton steps polish the root to rounding.
  template <class T>
  PODIA_HD T ray(const T& px, const T& py, const T& ux, const T& uy, const T& reach) const {
    using S = lane::scalar_t<T>;
    const T a = T(S(amplitude)), k = T(S(2 * std::numbers::pi / wavelength));
    const T M = lane::abs(uy) + a * k * lane::abs(ux);
    const T tol = T(S(1e-4));
    auto f = [&](const T& s) { return py + s * uy - a * podia::sin(k * (px + s * ux)); };
    T s = T(0);
    T fs = f(s);
    for (int it = 0; it < 200; ++it) {
      const auto go = (fs > tol) && (s <= reach);
      if (!lane::any(go)) break;
      s = lane::select(go, s + fs / M, s);
      fs = f(s);
    }
    for (int it = 0; it < 3; ++it) {
      T sn, cs;
      podia::sincos(k * (px + s * ux), sn, cs);
      const T fv = py + s * uy - a * sn;
      const T df = uy - a * k * ux * cs;
      const T step = fv / lane::select(df < T(0), df, T(-1));
      s = lane::select((s <= reach) && (df < T(0)), s - step, s);
    }
    return s;
  }
};

struct StairsTerrain {
  double width = 5.0;        ///< w, tread width
  double height_ = 0.5;      ///< h, riser height
  double reach_bound = 4.0;  ///< longest ray of interest; bounds the cells a ray visits

  template <class T>
  PODIA_HD T height(const T& x) const {
    using S = lane::scalar_t<T>;
    return T(S(height_)) * lane::floor(x * T(S(1.0 / width)));
  }

  /// Walks the ray cell by cell: in cell k (k w <= x < (k+1) w) it lands on the tread y = h k if
  /// it reaches that height inside the cell; else it leaves through a cell edge, and going +x
  /// it hits the riser there when it is below the next tread.
  template <class T>
  PODIA_HD T ray(const T& px, const T& py, const T& ux, const T& uy, const T& reach) const {
    using S = lane::scalar_t<T>;
    const T w = T(S(width)), h = T(S(height_));
    const T none = reach + T(1);
    T k = lane::floor(px * T(S(1.0 / width)));
    T result = none;
    auto open = uy < T(0);  // lanes still walking
    const T inv_uy = T(1) / lane::select(open, uy, T(-1));
    const auto right = ux > T(0);
    const T inv_ux = T(1) / lane::select(ux == T(0), T(1), ux);
    const int cells = int(reach_bound / width) + 3;
    for (int it = 0; it < cells; ++it) {
      const T tread = h * k;
      const T s_tread = (tread - py) * inv_uy;  // where the ray reaches the tread height
      const T x_tread = px + s_tread * ux;
      const auto lands = open && (x_tread >= k * w) && (x_tread < (k + T(1)) * w);
      result = lane::select(lands, s_tread, result);
      open = open && !lands;
      // leave the cell through its right (ux > 0) or left edge
      const T edge = lane::select(right, (k + T(1)) * w, k * w);
      const T s_edge = lane::select(ux == T(0), none, (edge - px) * inv_ux);
      const T y_edge = py + s_edge * uy;
      const auto riser = open && right && (y_edge < tread + h);
      result = lane::select(riser, s_edge, result);
      open = open && !riser && (s_edge <= reach);
      k = lane::select(right, k + T(1), k - T(1));
    }
    return result;
  }
};

/// A piecewise-linear height profile through the points (x_i, y_i), i = 0..n-1, x strictly
/// increasing, held level beyond its ends (y_0 before x_0, y_{n-1} after x_{n-1}): a profile
/// read from a file (`terrain = "profile"`) or a seeded rough ground tabulated on a grid
/// (`terrain = "rough"`). The table is shared and outlives the runs; the terrain holds a
/// pointer to it, so it never reaches a device (the CUDA backend refuses it and `auto` picks
/// the CPU). Both members work lane by lane: each lane's point lies on its own segment.
///   height: binary search for the segment, then the segment's line
///   ray:    exact: from the segment under P, segment by segment along sign(u_x), the ray's
///           crossing of each segment's line inside the segment (both are lines)
struct ProfileTerrain {
  std::shared_ptr<const std::vector<double>> xs, ys;  ///< (n) the table

  int size() const { return int(xs->size()); }

  /// Index i of the segment [x_i, x_{i+1}] holding x, -1 before x_0, n-1 after x_{n-1}.
  int segment(double x) const {
    const std::vector<double>& X = *xs;
    if (!(x >= X.front())) return -1;
    if (x >= X.back()) return int(X.size()) - 1;
    return int(std::upper_bound(X.begin(), X.end(), x) - X.begin()) - 1;
  }

  /// Height and slope of segment i (the level extensions for -1 and n-1).
  void line(int i, double& x0, double& y0, double& k) const {
    const std::vector<double>&X = *xs, &Y = *ys;
    const int n = int(X.size());
    if (i < 0) {
      x0 = X.front(), y0 = Y.front(), k = 0.0;
    } else if (i >= n - 1) {
      x0 = X.back(), y0 = Y.back(), k = 0.0;
    } else {
      x0 = X[std::size_t(i)], y0 = Y[std::size_t(i)];
      k = (Y[std::size_t(i) + 1] - y0) / (X[std::size_t(i) + 1] - x0);
    }
  }

  double height_at(double x) const {
    double x0, y0, k;
    line(segment(x), x0, y0, k);
    return y0 + k * (x - x0);
  }

  double ray_at(double px, double py, double ux, double uy, double reach) const {
    const double none = reach + 1.0;
    if (!(uy < 0.0)) return none;
    const int n = size();
    int i = segment(px);
    double s_in = 0.0;  // where the ray enters segment i
    for (int guard = 0; guard <= n + 1; ++guard) {
      double x0, y0, k;
      line(i, x0, y0, k);
      const double f_in = py + s_in * uy - (y0 + k * (px + s_in * ux - x0));  // height above the line
      if (f_in <= 0.0) return s_in;
      const double q = uy - k * ux;  // d f / d s along the segment
      // where the ray leaves the segment through its right (ux > 0) or left edge
      double s_out = std::numeric_limits<double>::infinity();
      if (ux > 0.0 && i < n - 1) s_out = ((*xs)[std::size_t(i) + 1] - px) / ux;
      if (ux < 0.0 && i >= 0) s_out = ((*xs)[std::size_t(i)] - px) / ux;
      if (q < 0.0) {
        const double s_hit = s_in - f_in / q;
        if (s_hit <= s_out) return s_hit > reach ? none : s_hit;
      }
      if (!(s_out <= reach)) return none;
      s_in = s_out;
      i += ux > 0.0 ? 1 : -1;
    }
    return none;
  }

  template <class T>
  T height(const T& x) const {
    return per_lane(x, [&](double v) { return height_at(v); });
  }

  template <class T>
  T ray(const T& px, const T& py, const T& ux, const T& uy, const T& reach) const {
    using S = lane::scalar_t<T>;
    constexpr std::size_t W = lane::width<T>;
    if constexpr (W == 1) {
      return T(S(ray_at(double(px), double(py), double(ux), double(uy), double(reach))));
    } else {
      alignas(64) S a[W], b[W], c[W], d[W], e[W];
      px.store_aligned(a), py.store_aligned(b), ux.store_aligned(c), uy.store_aligned(d),
          reach.store_aligned(e);
      for (std::size_t j = 0; j < W; ++j) a[j] = S(ray_at(a[j], b[j], c[j], d[j], e[j]));
      return T::load_aligned(a);
    }
  }

 private:
  template <class T, class F>
  static T per_lane(const T& x, F&& f) {
    using S = lane::scalar_t<T>;
    constexpr std::size_t W = lane::width<T>;
    if constexpr (W == 1) {
      return T(S(f(double(x))));
    } else {
      alignas(64) S a[W];
      x.store_aligned(a);
      for (std::size_t j = 0; j < W; ++j) a[j] = S(f(double(a[j])));
      return T::load_aligned(a);
    }
  }
};

/// The terrain of a batch (shared by its lanes), chosen once per batch with std::visit.
using Terrain = std::variant<FlatTerrain, WavyTerrain, StairsTerrain, ProfileTerrain>;

inline std::string terrain_name(const Terrain& t) {
  switch (t.index()) {
    case 0:
      return "flat";
    case 1:
      return "wavy";
    case 2:
      return "stairs";
    default:
      return "profile";
  }
}

}  // namespace podia
