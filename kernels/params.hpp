#pragma once
/// Constants of one sea star (docs/model.md §1-2), kept apart from its state (docs/design.md, rule 2).
///
///   mu = mg / gamma,  I = 0.04 mu D^2 (D = body length, default N d),
///   L = l_max - l_min,  Delta = l_max - l_c,
///   gravity in the substrate's frame (incline alpha): (-mg sin alpha, -mg cos alpha).
///
/// `Model` is one instance's values as the user gives them; `LaneParams<T>` holds the same
/// values for the W instances of one lane vector, with the derived constants the kernels use.
/// Every numeric constant is per lane, so one batch may mix the cells of a sweep; only the foot
/// count and the terrain are shared by a batch.
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "kernels/lane.hpp"
#include "kernels/model_keys.hpp"

namespace podia {

/// One instance's physical constants, one member a key of kernels/model_keys.hpp (defaults
/// there). Per-foot F_max lives with the feet (it may differ per foot).
struct Model {
#define PODIA_MODEL_MEMBER(key, type, def, ...) type key = def;
  PODIA_MODEL_KEYS(PODIA_MODEL_MEMBER)
#undef PODIA_MODEL_MEMBER

  double mu() const { return mg / gamma; }
  /// Moment of inertia; 0 for the point mass, whose tilt is frozen.
  double inertia() const { return spacing == 0.0 ? 0.0 : 0.04 * mu() * body_length * body_length; }
  /// Offset of foot n along the body axis: d_n = (n - (N-1)/2) d.
  double offset(int n) const { return (n - 0.5 * (feet - 1)) * spacing; }
};

/// cos and sin of an angle given in degrees, exact at the multiples of 90 (so a level
/// substrate's gravity is (0, -mg) to the bit, and a wall's has no stray 6e-17).
inline void cos_sin_degrees(double deg, double& c, double& s) {
  const double q = deg / 90.0;
  if (q == std::floor(q) && std::fabs(q) <= 4.0) {
    const int k = ((int(q) % 4) + 4) % 4;
    constexpr double cs[4] = {1.0, 0.0, -1.0, 0.0}, sn[4] = {0.0, 1.0, 0.0, -1.0};
    c = cs[k];
    s = sn[k];
    return;
  }
  const double a = deg * (std::numbers::pi / 180.0);
  c = std::cos(a);
  s = std::sin(a);
}

/// Gravity's components in the substrate's frame, (-mg_x, -mg_y) = (-mg sin alpha, -mg cos alpha);
/// at alpha = 0, mg_x = 0 and mg_y = mg exactly.
inline double gravity_along(const Model& m) {
  double c, s;
  cos_sin_degrees(m.incline, c, s);
  return m.mg * s;
}
inline double gravity_normal(const Model& m) {
  double c, s;
  cos_sin_degrees(m.incline, c, s);
  return m.mg * c;
}

/// The constants of W instances, one lane each, with what the kernels derive from them.
template <class T>
struct LaneParams {
  T mg, inv_mu, inv_I, cx, cy, cb;
  T l_min, l_max, l_o, kp;
  T L, l_mid, half_L;        ///< L = l_max - l_min, its midpoint and half
  T inv_rise, inv_fall;      ///< 1 / (L - Delta), 1 / Delta: slopes of Phi
  T sin_dtheta, cos_dtheta;  ///< of the step angle
  T e, tau, spacing;
  T bias;             ///< push/pull bias b: peak forces F_max (1 + m b), m = +1 push / -1 pull
  T mg_x, mg_y;       ///< gravity's along- and normal-substrate magnitudes, mg sin / cos alpha
  T adhesion;         ///< largest tension an attached foot holds (+inf: no limit, the key's 0)
  T friction;         ///< friction coefficient mu (+inf: no limit, the key's 0)
  T switch_band;      ///< hysteresis band eps: a foot switches once m e sin theta passes eps
  bool grip = false;  ///< some lane has a finite limit: the grip events are evaluated at all
};

/// Fills lane params from W models (pointer to W consecutive models, or one for a scalar).
template <class T>
LaneParams<T> load_params(const Model* const* models) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  auto gather = [&](auto f) {
    if constexpr (W == 1) {
      return T(S(f(*models[0])));
    } else {
      alignas(64) S v[W];
      for (std::size_t i = 0; i < W; ++i) v[i] = S(f(*models[i]));
      return T::load_aligned(v);
    }
  };
  LaneParams<T> p;
  p.mg = gather([](const Model& m) { return m.mg; });
  p.inv_mu = gather([](const Model& m) { return 1.0 / m.mu(); });
  p.inv_I = gather([](const Model& m) { return m.inertia() > 0 ? 1.0 / m.inertia() : 0.0; });
  p.cx = gather([](const Model& m) { return m.cx; });
  p.cy = gather([](const Model& m) { return m.cy; });
  p.cb = gather([](const Model& m) { return m.cb; });
  p.l_min = gather([](const Model& m) { return m.l_min; });
  p.l_max = gather([](const Model& m) { return m.l_max; });
  p.l_o = gather([](const Model& m) { return m.l_o; });
  p.kp = gather([](const Model& m) { return m.kp; });
  p.L = gather([](const Model& m) { return m.l_max - m.l_min; });
  p.l_mid = gather([](const Model& m) { return 0.5 * (m.l_max + m.l_min); });
  p.half_L = gather([](const Model& m) { return 0.5 * (m.l_max - m.l_min); });
  p.inv_rise = gather([](const Model& m) { return 1.0 / ((m.l_max - m.l_min) - (m.l_max - m.l_c)); });
  p.inv_fall = gather([](const Model& m) { return 1.0 / (m.l_max - m.l_c); });
  p.sin_dtheta = gather([](const Model& m) { return std::sin(m.dtheta); });
  p.cos_dtheta = gather([](const Model& m) { return std::cos(m.dtheta); });
  p.e = gather([](const Model& m) { return m.direction; });
  p.tau = gather([](const Model& m) { return m.tau; });
  p.spacing = gather([](const Model& m) { return m.spacing; });
  p.bias = gather([](const Model& m) { return m.bias; });
  p.mg_x = gather([](const Model& m) { return gravity_along(m); });
  p.mg_y = gather([](const Model& m) { return gravity_normal(m); });
  p.switch_band = gather([](const Model& m) { return m.switch_band; });
  constexpr double off = std::numeric_limits<double>::infinity();
  p.adhesion = gather([](const Model& m) { return m.adhesion > 0 ? m.adhesion : off; });
  p.friction = gather([](const Model& m) { return m.friction > 0 ? m.friction : off; });
  for (std::size_t i = 0; i < W; ++i) p.grip = p.grip || models[i]->adhesion > 0 || models[i]->friction > 0;
  return p;
}

}  // namespace podia
