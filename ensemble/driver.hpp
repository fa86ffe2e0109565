#pragma once
/// Integrates W lanes to t_end, each lane on its own clock: the loop around `step_round`.
///
/// A round advances every lane through the same instructions, but lanes need not be in the
/// same step: a lane whose step ended starts its next one at once instead of idling while a
/// neighbour works through its events (STYLE.md §5: a lane's progress is data). Each lane takes
/// steps of dt_lane = dt / 2^j, j its stiffness refinement (MODEL.md §6), and is sampled every
/// sample_dt of its own time. A lane that finishes or fails may be refilled with a new run.
/// Every lane follows exactly the operations it would follow alone, so results never depend
/// on lane neighbours, their refinement, or when they were refilled.
///
/// The one driver of every backend: CPU batches run it with lane vectors (W = 1 on the scalar
/// path), and a CUDA thread runs it with W = 1 over its columns of the block's state
/// (cuda/thread_run.hpp). So it is PODIA_HD plain C++: no allocation, no std:: call the device
/// lacks on the W = 1 path.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "kernels/instance.hpp"
#include "kernels/stepper.hpp"

namespace podia {

/// Step counts of a run: t_end and sample_dt as whole numbers of base steps.
struct Clock {
  double dt = 0.01;               ///< base step
  std::int64_t steps = 0;         ///< t_end / dt
  std::int64_t sample_every = 1;  ///< sample_dt / dt
};

/// Per-lane bookkeeping of `run_lanes` (plain scalars: it runs once per lane per round).
template <std::size_t W>
struct LaneSchedule {
  bool active[W] = {};        ///< holds a run that is not finished
  int refine[W] = {};         ///< j: the lane steps with dt / 2^j
  std::int64_t done[W] = {};  ///< steps completed
};

/// Integrates the runs in the lanes of `L` (those marked active in `sched`) to t_end: `feet`
/// feet, foot arrays `f`, event scratch `ev`.
///   on_sample(const double* t, const bool* which): lanes `which` reached a sample time t[k]
///   on_finish(k) -> bool: lane k finished (t_end reached or failed); return true after packing
///     a new run into lane k (and setting sched.refine[k] and `p` for it) to keep it busy.
template <class T, class Ter, class Obs, class Sample, class Finish>
PODIA_HD void run_lanes(LaneParams<T>& p, Lanes<T>& L, int feet, const Feet<T>& f, const EventScratch<T>& ev,
                        const Ter& terrain, const StepConfig& cfg, const Clock& clock,
                        LaneSchedule<lane::width<T>>& sched, Obs& obs, Sample&& on_sample,
                        Finish&& on_finish) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  auto load = [](const S* a) {
    if constexpr (W == 1)
      return T(a[0]);
    else
      return T::load_aligned(a);
  };
  // dt_step: each lane's step length as a lane value, written only when a run enters the lane:
  // a step's length then reaches the round from a vector load of settled memory. (Scalar
  // stores just before the load would stall it on the failed store-to-load forwarding, and
  // the whole next round waits on its step length.)
  alignas(64) S dt_step[W] = {}, t_next[W] = {};
  bool which[W];
  double when[W];
  StepProgress<T> prog;
  double dt_lane[W];                         // dt / 2^j of each lane's run (set when a run enters the lane)
  std::int64_t to_sample[W], steps_lane[W];  // steps to the next sample; steps to t_end
  // Lane sets as bits (lane k is bit k), visited in increasing k: a round's bookkeeping costs
  // one pass over the lanes whose step ended, not over all W.
  using Bits = unsigned;
  auto each = [](Bits m, auto&& fn) {
    if constexpr (W == 1) {
      if (m & 1u) fn(std::size_t(0));
    } else {
      for (; m != 0; m &= m - 1) fn(std::size_t(std::countr_zero(m)));
    }
  };
  Bits active = 0;
  for (std::size_t k = 0; k < W; ++k) active |= Bits(sched.active[k]) << k;
  auto enter = [&](std::size_t k) {                    // a run enters lane k
    dt_lane[k] = ::ldexp(clock.dt, -sched.refine[k]);  // exact: the same as std::ldexp
    dt_step[k] = S(dt_lane[k]);
    to_sample[k] = clock.sample_every << sched.refine[k];
    steps_lane[k] = clock.steps << sched.refine[k];
  };
  for (std::size_t k = 0; k < W; ++k) enter(k);
  // Double lanes keep their steps done as a lane value too, so a step's end (done + 1) dt_lane
  // is one vector multiply, the same IEEE product as the scalar one, with no scalar stores
  // for the next load to wait on. (Float lanes round the double product to float: per lane.)
  constexpr bool done_as_lanes = std::is_same_v<S, double>;
  alignas(64) S done0[W];
  for (std::size_t k = 0; k < W; ++k) done0[k] = S(sched.done[k]);
  T done_v = load(done0);
  // Begins the next step of each lane in `fresh` (new runs: their first).
  auto begin_steps = [&](Bits fresh) {
    const auto mask = lane::from_bits<T>(fresh);
    const T dt_v = load(dt_step);
    prog.rest = lane::select(mask, lane::select(lane::from_bits<T>(active), dt_v, T(0)), prog.rest);
    if constexpr (done_as_lanes) {
      prog.t_next = lane::select(mask, (done_v + T(1)) * dt_v, prog.t_next);
    } else {
      each(fresh, [&](std::size_t k) { t_next[k] = S(double(sched.done[k] + 1) * dt_lane[k]); });
      prog.t_next = lane::select(mask, load(t_next), prog.t_next);
    }
    prog.rounds = lane::select(mask, T(0), prog.rounds);
    prog.start = select_body(mask, L.body, prog.start);
  };
  prog = {T(0), T(0), T(0), L.body};
  static_assert(W < 32, "lane sets are bits of an unsigned");
  begin_steps((Bits(1) << W) - 1);
  prime_events(p, feet, f, terrain, L, ev);
  while (active != 0) {
    const Bits ended = lane::bits(step_round(p, feet, f, terrain, cfg, L, ev, prog, obs)) & active;
    if constexpr (done_as_lanes) done_v = done_v + lane::select(lane::from_bits<T>(ended), T(1), T(0));
    // Most rounds end some lanes' steps and nothing else; samples, finished and failed runs
    // get their own passes only when a lane has one.
    Bits sampled = 0, stop = lane::bits(L.alive < T(0.5)) & active;
    each(ended, [&](std::size_t k) {
      ++sched.done[k];
      if (--to_sample[k] == 0) sampled |= Bits(1) << k;
      if (sched.done[k] >= steps_lane[k]) stop |= Bits(1) << k;
    });
    if (sampled != 0) {
      for (std::size_t k = 0; k < W; ++k) which[k] = (sampled >> k) & 1u;
      each(sampled, [&](std::size_t k) {
        to_sample[k] = clock.sample_every << sched.refine[k];
        when[k] = double(sched.done[k]) * dt_lane[k];
      });
      on_sample(when, which);
    }
    Bits fresh = ended & ~stop, refilled = 0;
    each(stop, [&](std::size_t k) {
      active &= ~(Bits(1) << k);
      sched.active[k] = false;
      if (on_finish(k)) {  // a new run in lane k
        sched.active[k] = true;
        sched.done[k] = 0;
        enter(k);
        active |= Bits(1) << k;
        refilled |= Bits(1) << k;
      }
    });
    if (active == 0) break;
    if constexpr (done_as_lanes)
      if (refilled != 0) done_v = lane::select(lane::from_bits<T>(refilled), T(0), done_v);
    fresh |= refilled;
    if (fresh != 0) begin_steps(fresh);
    if (refilled != 0) {  // the new runs' event values; the other lanes keep theirs
      prog.rates_known = false;
      event_values_where(p, feet, f, terrain, L.body, L.t, ev, lane::from_bits<T>(refilled));
    }
  }
}

/// run_lanes over a CPU batch's own storage.
template <class T, class Ter, class Obs, class Sample, class Finish>
void run_lanes(LaneParams<T>& p, BatchStorage<T>& b, const Ter& terrain, const StepConfig& cfg,
               const Clock& clock, LaneSchedule<lane::width<T>>& sched, Obs& obs, Sample&& on_sample,
               Finish&& on_finish) {
  run_lanes(p, b.lanes, b.feet, b.view(), b.scratch(), terrain, cfg, clock, sched, obs, on_sample, on_finish);
}

/// Integrates one batch, no refills. `on_sample(double t)` suits one lane (the scalar path);
/// lane vectors take `on_sample(const double* t, const bool* which)`.
template <class T, class Ter, class Obs, class Sample>
void run_batch(const LaneParams<T>& p, BatchStorage<T>& b, const Ter& terrain, const StepConfig& cfg,
               const Clock& clock, const int* refine /* W exponents j */, Obs& obs, Sample&& on_sample) {
  constexpr std::size_t W = lane::width<T>;
  LaneSchedule<W> sched;
  for (std::size_t k = 0; k < W; ++k) {
    sched.active[k] = true;
    sched.refine[k] = refine[k];
  }
  LaneParams<T> lp = p;
  auto sample = [&](const double* t, const bool* which) {
    if constexpr (std::is_invocable_v<Sample, const double*, const bool*>) {
      on_sample(t, which);
    } else {
      static_assert(W == 1,
                    "lane vectors sample lanes at their own times: take (const double*, const bool*)");
      if (which[0]) on_sample(t[0]);
    }
  };
  run_lanes(lp, b, terrain, cfg, clock, sched, obs, sample, [](std::size_t) { return false; });
}

}  // namespace podia
