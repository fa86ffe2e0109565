#pragma once
/// The foot angle that the order parameter reads (docs/model.md §4): with body point
/// P_n = (x + d_n cos beta, y + d_n sin beta) and ground point G_n, v = P_n - G_n and
///   theta_n = atan2(-v_x, v_y)          (0: the foot straight below its body point)
/// in podia::atan2 (kernels/trig.hpp), never std::atan2, so every lane type and the GPU
/// report the same bits. A detached foot has no angle here: its sampler reports the swing angle.
#include "kernels/foot.hpp"
#include "kernels/state.hpp"
#include "kernels/trig.hpp"

namespace podia {

/// theta_n of foot n for body state s, given cos / sin of its tilt (`cbeta`, `sbeta`).
template <class T>
PODIA_HD inline T foot_angle(const LaneParams<T>& p, int feet, const Feet<T>& f, const Body<T>& s, int n,
                             const T& cbeta, const T& sbeta) {
  const T dn = foot_offset(n, feet, p);
  return podia::atan2(f.gx[n] - (s.x + dn * cbeta), (s.y + dn * sbeta) - f.gy[n]);
}

}  // namespace podia
