#pragma once
/// State of W instances in lockstep, structure of arrays (docs/design.md, rule 2).
///
///   Body<T>:  x, y, beta (tilt), vx, vy, w (= beta'), W (active work)      one T each
///   Feet<T>:  foot_gx, foot_gy   ground point G_n                         (feet) x T
///             foot_mode          +1 pushing, -1 pulling                   (feet) x T
///             foot_att           1 attached, 0 detached (recovery)        (feet) x T
///             foot_ready         time the recovery stroke ends            (feet) x T
///             foot_fmax          F_max of the foot                        (feet) x T
/// Each T holds W instances, instance fastest. A view reaches foot n at p[n * stride]: stride 1
/// for a CPU batch (an array of lane vectors), the instance count for one CUDA thread's column.
/// Lane vectors only ever live in CPU batches, so for them the stride is 1 at compile time: a
/// foot loop then walks its fourteen arrays with one index instead of fourteen pointers, which
/// had spilled to the stack (BENCHMARKS.md).
#include <cassert>
#include <cstddef>
#include <vector>

#include "kernels/lane.hpp"

namespace podia {

template <class T>
struct Body {
  T x, y, beta, vx, vy, w, W;
};

/// Failure clauses the integrator detects (docs/model.md §4); the stall clause is the analysis'.
enum FailBits : int { fail_none = 0, fail_nonfinite = 1, fail_touch = 2, fail_tilt = 4 };

template <class T>
struct Strided {
  T* p = nullptr;
  std::ptrdiff_t stride = 1;
  PODIA_HD T& operator[](int n) const {
    if constexpr (lane::width < T >> 1) {
      assert(stride == 1);
      return p[n];
    } else {
      return p[n * stride];
    }
  }
};

template <class T>
struct Feet {
  Strided<T> gx, gy, mode, att, ready, fmax;
  /// Derived from att, mode and fmax (foot_amplitudes): amp = att (m F_max), akp = att k_p.
  Strided<T> amp, akp;
  /// The piece of Phi a foot's force is held on through a trial (`held_profile`): 0 none (Phi
  /// as written, kinks ignored), 1 zero (l < l_min), 2 rising, 3 falling. Set by the stepper at
  /// each round's start from the kink functions' signs (`kink_piece`), so it is derived too.
  Strided<T> seg;
};

/// Everything about one lane vector's run that is not a foot array.
template <class T>
struct Lanes {
  Body<T> body;
  T t;          ///< each lane's own clock
  T alive;      ///< 1 while integrating, 0 once failed (frozen)
  T fail;       ///< FailBits of the first failure
  T fail_time;  ///< when it failed
};

/// Per-foot scratch of the event stage: the event functions at the start of the sub-step
/// (g*), their rates (d*), and the located fraction of each (frac*).
///   A: attached -> l - l_max (detach); detached -> min(t - ready, l_max - s_ray) (attach)
///   B: attached -> m e sin(theta) with m = +1 push / -1 pull: > 0 when the mode is wrong
///   C: the body point's depth below the terrain (touch)
///   Ke: attached -> l - l_min; Kp: attached -> s / (L - Delta) - (L - s) / Delta (Phi's peak);
///       detached -> -1 (their rates follow from dA: dl and m dl (1/(L - Delta) + 1/Delta))
///   D, F: attached -> the grip functions (adhesion, friction; kernels/events.hpp), detached -> -1;
///       read and written only when LaneParams::grip
template <class T>
struct EventScratch {
  Strided<T> gA, gB, gC, dA, dB, fracA, fracB, fracC;
  Strided<T> gKe, gKp, fracKe, fracKp;
  Strided<T> gD, gF, fracD, fracF;
};

/// Owning storage for one CPU batch of W instances with `feet` feet.
template <class T>
struct BatchStorage {
  int feet = 0;
  Lanes<T> lanes{};
  std::vector<T> gx, gy, mode, att, ready, fmax, amp, akp, seg;
  std::vector<T> gA, gB, gC, dA, dB, fracA, fracB, fracC, gKe, gKp, fracKe, fracKp;
  std::vector<T> gD, gF, fracD, fracF;

  explicit BatchStorage(int n = 0) { resize(n); }
  void resize(int n) {
    feet = n;
    for (auto* v :
         {&gx, &gy,    &mode,  &att,   &ready, &fmax, &amp,    &akp,    &seg, &gA, &gB,    &gC,   &dA,
          &dB, &fracA, &fracB, &fracC, &gKe,   &gKp,  &fracKe, &fracKp, &gD,  &gF, &fracD, &fracF})
      v->assign(std::size_t(n), T(0));
  }
  Feet<T> view() {
    return {{gx.data()},   {gy.data()},  {mode.data()}, {att.data()}, {ready.data()},
            {fmax.data()}, {amp.data()}, {akp.data()},  {seg.data()}};
  }
  EventScratch<T> scratch() {
    return {{gA.data()},    {gB.data()},    {gC.data()},    {dA.data()},   {dB.data()},     {fracA.data()},
            {fracB.data()}, {fracC.data()}, {gKe.data()},   {gKp.data()},  {fracKe.data()}, {fracKp.data()},
            {gD.data()},    {gF.data()},    {fracD.data()}, {fracF.data()}};
  }
};

}  // namespace podia
