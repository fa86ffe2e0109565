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
#include <algorithm>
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
  bool active[W] = {};             ///< holds a run that is not finished
  int refine[W] = {};              ///< j: the lane steps with dt / 2^j
  std::int64_t done[W] = {};       ///< steps completed
};

/// Integrates the runs in the lanes of `b` (those marked active in `sched`) to t_end.
///   on_sample(const double* t, const bool* which): lanes `which` reached a sample time t[k]
///   on_finish(k) -> bool: lane k finished (t_end reached or failed); return true after packing
///     a new run into lane k (and setting sched.refine[k] and `p` for it) to keep it busy.
template <class T, class Ter, class Obs, class Sample, class Finish>
void run_lanes(LaneParams<T>& p, BatchStorage<T>& b, const Ter& terrain, const StepConfig& cfg, const Clock& clock,
               LaneSchedule<lane::width<T>>& sched, Obs& obs, Sample&& on_sample, Finish&& on_finish) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  const Feet<T> f = b.view();
  const EventScratch<T> ev = b.scratch();
  auto load = [](const S* a) {
    if constexpr (W == 1) return T(a[0]);
    else return T::load_aligned(a);
  };
  auto store = [](const T& v, S* a) {
    if constexpr (W == 1) a[0] = v;
    else v.store_aligned(a);
  };
  alignas(64) S rest[W] = {}, t_next[W] = {}, alive[W], ended[W];
  bool fresh[W], which[W];
  double when[W];
  StepProgress<T> prog;
  double dt_lane[W];  // dt / 2^j of each lane's run (set when a run enters the lane)
  std::int64_t to_sample[W], steps_lane[W];  // steps to the next sample; steps to t_end
  auto enter = [&](std::size_t k) {  // a run enters lane k
    dt_lane[k] = std::ldexp(clock.dt, -sched.refine[k]);
    to_sample[k] = clock.sample_every << sched.refine[k];
    steps_lane[k] = clock.steps << sched.refine[k];
  };
  for (std::size_t k = 0; k < W; ++k) enter(k);
  auto dt_of = [&](std::size_t k) { return dt_lane[k]; };
  // Begins the next step of each lane in `fresh` (new runs: their first).
  auto begin_steps = [&]() {
    alignas(64) S f_arr[W];
    for (std::size_t k = 0; k < W; ++k) {  // every lane; only the `fresh` ones are kept
      rest[k] = sched.active[k] ? S(dt_of(k)) : S(0);
      t_next[k] = S(double(sched.done[k] + 1) * dt_of(k));
      f_arr[k] = fresh[k] ? S(1) : S(0);
    }
    T m_rest = load(rest), m_next = load(t_next);
    const auto mask = load(f_arr) > T(0.5);
    prog.rest = lane::select(mask, m_rest, prog.rest);
    prog.t_next = lane::select(mask, m_next, prog.t_next);
    prog.rounds = lane::select(mask, T(0), prog.rounds);
    prog.start = select_body(mask, b.lanes.body, prog.start);
  };
  prog = {T(0), T(0), T(0), b.lanes.body};
  std::fill(fresh, fresh + W, true);
  begin_steps();
  prime_events(p, b.feet, f, terrain, b.lanes, ev);
  bool any_active = false;
  for (std::size_t k = 0; k < W; ++k) any_active = any_active || sched.active[k];
  for (;;) {
    const auto ended_mask = step_round(p, b.feet, f, terrain, cfg, b.lanes, ev, prog, obs);
    store(lane::select(ended_mask, T(1), T(0)), ended);
    store(b.lanes.alive, alive);
    // Most rounds end some lanes' steps and nothing else: one pass over the lanes counts
    // them; samples, finished and failed runs get their own passes only when a lane has one.
    bool any_sample = false, any_fresh = false, any_stop = false, refilled = false;
    for (std::size_t k = 0; k < W; ++k) {
      const bool e = sched.active[k] && ended[k] != S(0);
      sched.done[k] += std::int64_t(e);
      to_sample[k] -= std::int64_t(e);
      which[k] = e && to_sample[k] == 0;
      fresh[k] = e;
      any_sample = any_sample || which[k];
      any_fresh = any_fresh || e;
      any_stop = any_stop || (sched.active[k] && (alive[k] < S(0.5) || sched.done[k] >= steps_lane[k]));
    }
    if (any_sample) {
      for (std::size_t k = 0; k < W; ++k) {
        if (!which[k]) continue;
        to_sample[k] = clock.sample_every << sched.refine[k];
        when[k] = double(sched.done[k]) * dt_of(k);
      }
      on_sample(when, which);
    }
    if (any_stop) {
      any_active = false;
      for (std::size_t k = 0; k < W; ++k) {
        if (sched.active[k] && (alive[k] < S(0.5) || sched.done[k] >= steps_lane[k])) {
          sched.active[k] = false;
          fresh[k] = false;
          if (on_finish(k)) {  // a new run in lane k
            sched.active[k] = true;
            sched.done[k] = 0;
            enter(k);
            fresh[k] = any_fresh = refilled = true;
          }
        }
        any_active = any_active || sched.active[k];
      }
    }
    if (!any_active) break;
    if (any_fresh) begin_steps();
    if (refilled) {  // the new runs' event values; the other lanes keep theirs
      prog.rates_known = false;
      alignas(64) S r_arr[W];
      for (std::size_t k = 0; k < W; ++k) r_arr[k] = fresh[k] && sched.done[k] == 0 ? S(1) : S(0);
      event_values_where(p, b.feet, f, terrain, b.lanes.body, b.lanes.t, ev, load(r_arr) > T(0.5));
    }
  }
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
      static_assert(W == 1, "lane vectors sample lanes at their own times: take (const double*, const bool*)");
      if (which[0]) on_sample(t[0]);
    }
  };
  run_lanes(lp, b, terrain, cfg, clock, sched, obs, sample, [](std::size_t) { return false; });
}

}  // namespace podia
