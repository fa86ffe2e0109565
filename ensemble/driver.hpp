#pragma once
/// Integrates one batch of W lanes from its current time to t_end: the fixed-step loop around
/// `podia::step`, with each lane's own step length.
///
/// A lane whose step must be shorter than the base dt (stiffness, MODEL.md §6) takes
/// dt_lane = dt / 2^j. The batch ticks at the finest dt / 2^jmax; a lane steps on every
/// 2^(jmax - j)-th tick and idles (h = 0, the same instructions) in between, so each lane
/// follows exactly the steps it would take alone: results never depend on lane neighbours.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "kernels/instance.hpp"
#include "kernels/stepper.hpp"

namespace podia {

/// Step counts of a run: t_end and sample_dt as whole numbers of base steps.
struct Clock {
  double dt = 0.01;            ///< base step
  std::int64_t steps = 0;      ///< t_end / dt
  std::int64_t sample_every = 1;  ///< sample_dt / dt
};

template <class T, class Ter, class Obs, class Sample>
void run_batch(const LaneParams<T>& p, BatchStorage<T>& b, const Ter& terrain, const StepConfig& cfg,
               const Clock& clock, const int* refine /* W exponents j */, Obs& obs, Sample&& on_sample) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  int jmax = 0;
  for (std::size_t i = 0; i < W; ++i) jmax = std::max(jmax, refine[i]);
  const std::int64_t ticks_per_step = std::int64_t(1) << jmax;
  const double dt_min = std::ldexp(clock.dt, -jmax);
  std::array<std::int64_t, W> period{};
  bool uniform = true;
  for (std::size_t i = 0; i < W; ++i) {
    period[i] = std::int64_t(1) << (jmax - refine[i]);
    uniform = uniform && period[i] == period[0];
  }
  const Feet<T> f = b.view();
  const EventScratch<T> ev = b.scratch();
  prime_events(p, b.feet, f, terrain, b.lanes, ev);
  const std::int64_t ticks = clock.steps * ticks_per_step;
  const std::int64_t sample_ticks = clock.sample_every * ticks_per_step;
  alignas(64) S h_arr[W], t_arr[W];
  for (std::int64_t i = 0; i < ticks; ++i) {
    T h, t_next;
    if (uniform) {
      if (i % period[0] != 0) continue;
      h = T(S(std::ldexp(clock.dt, -refine[0])));
      t_next = T(S(double(i + period[0]) * dt_min));
    } else {
      for (std::size_t k = 0; k < W; ++k) {
        const bool active = i % period[k] == 0;
        h_arr[k] = active ? S(std::ldexp(clock.dt, -refine[k])) : S(0);
        t_arr[k] = S(double(i + period[k]) * dt_min);
      }
      if constexpr (W == 1) {
        h = h_arr[0];
        t_next = t_arr[0];
      } else {
        h = T::load_aligned(h_arr);
        t_next = T::load_aligned(t_arr);
      }
    }
    step(p, b.feet, f, terrain, cfg, b.lanes, ev, h, t_next, obs);
    if ((i + 1) % sample_ticks == 0) on_sample(double(i + 1) * dt_min);
    if (!lane::any(b.lanes.alive > T(0.5))) break;  // every lane failed: nothing left to do
  }
}

}  // namespace podia
