#pragma once
/// Terrain profiles (MODEL.md §1 "Terrain"). A profile is a small type with two members,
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
#include <cmath>
#include <numbers>
#include <string>
#include <variant>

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

/// The terrain of a batch (shared by its lanes), chosen once per batch with std::visit.
using Terrain = std::variant<FlatTerrain, WavyTerrain, StairsTerrain>;

inline std::string terrain_name(const Terrain& t) {
  switch (t.index()) {
    case 0:
      return "flat";
    case 1:
      return "wavy";
    default:
      return "stairs";
  }
}

}  // namespace podia
