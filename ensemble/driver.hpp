#pragma once
/// Integrates W lanes to t_end, each lane on its own clock: the loop around `step_round`.
///
/// A round advances every lane through the same instructions, but lanes need not be in the
/// same step: a lane whose step ended starts its next one at once instead of idling while a
/// neighbour works through its events (docs/design.md, rule 3: a lane's progress is data). Each lane takes
/// steps of dt_lane = dt / 2^j, j its stiffness refinement (docs/model.md §6), and is sampled every
/// sample_dt of its own time. With StepConfig::restart a step that ends at a located event is
/// followed by a full dt_lane from there (docs/model.md "Where the next step starts"). A lane that finishes
/// or fails may be refilled with a new run. Every lane follows exactly the operations it would follow alone,
/// so results never depend on lane neighbours, their refinement, or when they were refilled.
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

/// When a run's lanes step, end and are sampled. Steps lie on the grid j dt_lane whatever
/// the sampling (dt_lane = dt / 2^j), so sampling never changes a trajectory. (With
/// StepConfig::restart the grid moves to each step-ending event, samples are always dense, and
/// the run ends at the grid's end below.)
///   - t_end a whole number of steps (`whole_end`): the run is `steps` steps; else a last,
///     shorter step ends exactly at t_end.
///   - sample_dt and t_end whole numbers of steps (`sample_every` >= 1): samples are step
///     ends, as they always were; else (`sample_every` = 0) samples are dense, at exactly k sample_dt
///     (k = 1 .. `samples`), from the interpolant of the sub-step that holds them
///     (kernels/stepper.hpp `DenseSpan`); one that falls on a step's end is that end state.
/// `make_clock` derives it; `Clock{dt, steps, sample_every}` is a whole-step clock.
struct Clock {
  double dt = 0.01;               ///< base step
  std::int64_t steps = 0;         ///< t_end / dt, whole steps (rounded down when t_end is not whole)
  std::int64_t sample_every = 1;  ///< sample_dt / dt when whole; 0: dense samples
  bool whole_end = true;          ///< t_end = steps dt; else the end is t_end
  double t_end = 0;               ///< the end time, when not whole_end
  double sample_dt = 0;           ///< the dense sampling interval (sample_every = 0)
  std::int64_t samples = 0;       ///< dense samples after t = 0: k sample_dt <= t_end
};

/// a / b as a whole number n when it is one (to 1e-9 relative: the decimal multiples a
/// config writes, 0.05 / 0.01), else -1; `below` receives floor(a / b) either way.
PODIA_HD inline std::int64_t whole_ratio(double a, double b, std::int64_t& below) {
  const double r = a / b, n = ::round(r);
  below = std::int64_t(::floor(r));
  if (::fabs(r - n) <= 1e-9 * (n > 1 ? n : 1.0)) {
    below = std::int64_t(n);
    return std::int64_t(n);
  }
  return -1;
}

/// The clock of a run to t_end with base step dt, sampled every sample_dt.
inline Clock make_clock(double dt, double t_end, double sample_dt) {
  Clock c;
  c.dt = dt;
  c.t_end = t_end;
  c.sample_dt = sample_dt;
  c.whole_end = whole_ratio(t_end, dt, c.steps) >= 0;
  std::int64_t below = 0;
  const std::int64_t every = whole_ratio(sample_dt, dt, below);
  // step-end samples count steps, which a shorter last step would end off the sample grid
  c.sample_every = every >= 1 && c.whole_end ? every : 0;
  whole_ratio(t_end, sample_dt, c.samples);
  return c;
}

/// Per-lane bookkeeping of `run_lanes` (plain scalars: it runs once per lane per round).
template <std::size_t W>
struct LaneSchedule {
  bool active[W] = {};        ///< holds a run that is not finished
  int refine[W] = {};         ///< j: the lane steps with dt / 2^j
  std::int64_t done[W] = {};  ///< steps completed
};

/// Integrates the runs in the lanes of `L` (those marked active in `sched`) to t_end: `feet`
/// feet, foot arrays `f`, event scratch `ev`.
///   on_sample(const double* t, const bool* which): lanes `which` reached a sample time t[k];
///     it reads their state from `L` (and `f`): on a dense clock, a sample inside a step is
///     called from within the round with L.body set to the interpolated state (restored after)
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
  auto put = [](const T& v, S* a) {
    if constexpr (W == 1)
      a[0] = v;
    else
      v.store_aligned(a);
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
  // A clock whose t_end is not a whole number of steps: each lane's last step is shorter
  // (`last_rest`) and ends at t_end exactly. Lanes whose run has such a step are `tail` bits.
  const bool any_tail = !clock.whole_end;
  alignas(64) S last_rest[W] = {}, t_end_s[W] = {};
  // A dense clock: lane k's next sample is number next_k[k], at next_t[k] = next_k[k] sample_dt
  // (infinity when none is left), also as the lane value `next_v` the hook compares.
  // With cfg.restart (and located events), a step that ends at an event is followed by a full
  // step from there: lane k's steps lie on the grid anchor_k + c dt_lane, re-anchored at each
  // such event, its last step ends at end_s[k], and its samples are dense.
  const bool restart = cfg.restart && cfg.locate;
  const bool dense = clock.sample_every == 0 || restart;
  std::int64_t next_k[W] = {};
  double next_t[W] = {};
  alignas(64) S next_s[W] = {}, t_now[W] = {};
  alignas(64) S end_s[W] = {};  // restart: each lane's end time (its grid's, or t_end)
  // Lane sets as bits (lane k is bit k), visited in increasing k: a round's bookkeeping costs
  // one pass over the lanes whose step ended, not over all W.
  using Bits = unsigned;
  Bits tail = 0;
  auto each = [](Bits m, auto&& fn) {
    if constexpr (W == 1) {
      if (m & 1u) fn(std::size_t(0));
    } else {
      for (; m != 0; m &= m - 1) fn(std::size_t(std::countr_zero(m)));
    }
  };
  Bits active = 0;
  for (std::size_t k = 0; k < W; ++k) active |= Bits(sched.active[k]) << k;
  auto set_next = [&](std::size_t k, std::int64_t n) {  // lane k's next dense sample is number n
    next_k[k] = n;
    next_t[k] = n <= clock.samples ? double(n) * clock.sample_dt : HUGE_VAL;
    next_s[k] = S(next_t[k]);
  };
  auto enter = [&](std::size_t k) {                    // a run enters lane k
    dt_lane[k] = ::ldexp(clock.dt, -sched.refine[k]);  // exact: the same as std::ldexp
    dt_step[k] = S(dt_lane[k]);
    to_sample[k] = clock.sample_every << sched.refine[k];
    steps_lane[k] = clock.steps << sched.refine[k];
    if (any_tail) {  // whole steps of dt_lane, then a shorter one to t_end if needed
      std::int64_t full = 0;
      const bool whole = whole_ratio(clock.t_end, dt_lane[k], full) >= 0;
      steps_lane[k] = whole ? full : full + 1;
      tail = whole ? tail & ~(Bits(1) << k) : tail | (Bits(1) << k);
      last_rest[k] = S(clock.t_end - double(full) * dt_lane[k]);
      t_end_s[k] = S(clock.t_end);
    }
    end_s[k] = (tail >> k) & 1u ? S(clock.t_end) : S(double(steps_lane[k]) * dt_lane[k]);
    if (dense) set_next(k, 1);
  };
  for (std::size_t k = 0; k < W; ++k) enter(k);
  T next_v = load(next_s);
  // Double lanes keep their steps done as a lane value too, so a step's end (done + 1) dt_lane
  // is one vector multiply, the same IEEE product as the scalar one, with no scalar stores
  // for the next load to wait on. (Float lanes round the double product to float: per lane.)
  constexpr bool done_as_lanes = std::is_same_v<S, double>;
  alignas(64) S done0[W];
  for (std::size_t k = 0; k < W; ++k) done0[k] = S(sched.done[k]);
  T done_v = load(done0);
  // restart: each lane's grid anchor and full steps since it, and the end its step was planned
  // to reach (a step that ended elsewhere ended at an event)
  T anchor = L.t, count = T(0), planned = T(0);
  // restart: begins the next step of each lane in `fresh` at anchor + (count + 1) dt_lane, or
  // at its end when that is within 1e-3 dt_lane; `renew` lanes (new runs, and lanes past their
  // window) get max_events located rounds again, for the dt_lane that follows.
  auto begin_restart = [&](Bits fresh, Bits renew) {
    const auto mask = lane::from_bits<T>(fresh);
    const T dt_v = load(dt_step), end_v = load(end_s);
    T next = lane::fma(count + T(1), dt_v, anchor);
    const auto last = next >= lane::fnma(T(S(1e-3)), dt_v, end_v);
    next = lane::select(last, end_v, next);
    const T h = lane::select(last, end_v - L.t, dt_v);
    prog.rest = lane::select(mask, lane::select(lane::from_bits<T>(active), h, T(0)), prog.rest);
    prog.t_next = lane::select(mask, next, prog.t_next);
    planned = lane::select(mask, next, planned);
    const auto again = mask && (lane::from_bits<T>(renew) || (L.t >= prog.window));
    prog.rounds = lane::select(again, T(0), prog.rounds);
    prog.window = lane::select(again, L.t + dt_v, prog.window);
    prog.start = select_body(mask, L.body, prog.start);
  };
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
    if (any_tail) {  // lanes starting their run's shorter last step
      Bits last = 0;
      each(fresh & tail & active, [&](std::size_t k) {
        if (sched.done[k] + 1 == steps_lane[k]) last |= Bits(1) << k;
      });
      if (last != 0) {
        const auto m = lane::from_bits<T>(last);
        prog.rest = lane::select(m, load(last_rest), prog.rest);
        prog.t_next = lane::select(m, load(t_end_s), prog.t_next);
      }
    }
    prog.rounds = lane::select(mask, T(0), prog.rounds);
    prog.start = select_body(mask, L.body, prog.start);
  };
  // Hands on_sample the lanes `due`, each at its next sample time (L as it stands), and
  // moves their next sample on.
  auto take = [&](Bits due) {
    for (std::size_t k = 0; k < W; ++k) which[k] = (due >> k) & 1u;
    each(due, [&](std::size_t k) { when[k] = next_t[k]; });
    on_sample(when, which);
    each(due, [&](std::size_t k) { set_next(k, next_k[k] + 1); });
    next_v = load(next_s);
  };
  // The dense-output hook (kernels/stepper.hpp): every sample inside this round's sub-step,
  // from the trial's interpolant, before the sub-step's events; several may fall in one.
  auto hook = [&](Lanes<T>& lanes, const auto& span) {
    if (!dense) return;
    for (;;) {
      const Bits due = lane::bits(span.live && (next_v >= span.t0) && (next_v < span.t1)) & active;
      if (due == 0) return;
      const Body<T> kept = lanes.body;
      lanes.body = select_body(lane::from_bits<T>(due), span.at(next_v), kept);
      take(due);
      lanes.body = kept;
    }
  };
  prog = {T(0), T(0), T(0), L.body};
  static_assert(W < 32, "lane sets are bits of an unsigned");
  if (restart)
    begin_restart((Bits(1) << W) - 1, (Bits(1) << W) - 1);
  else
    begin_steps((Bits(1) << W) - 1);
  prime_events(p, feet, f, terrain, L, ev);
  while (active != 0) {
    const Bits ended = lane::bits(step_round(p, feet, f, terrain, cfg, L, ev, prog, obs, hook)) & active;
    Bits finished = 0;  // restart: lanes whose step ended at their run's end
    if (restart) {
      const auto end_mask = lane::from_bits<T>(ended);
      // ended at an event: the grid moves there; and every 2^20 full steps, so that a float
      // lane's count stays exact (a count of 2^24 would no longer move its clock)
      const auto cut = end_mask && ((L.t != planned) || (count + T(1) >= T(S(1 << 20))));
      anchor = lane::select(cut, L.t, anchor);
      count = lane::select(cut, T(0), lane::select(end_mask, count + T(1), count));
      finished = lane::bits(end_mask && (L.t >= load(end_s))) & ended;
    } else if constexpr (done_as_lanes) {
      done_v = done_v + lane::select(lane::from_bits<T>(ended), T(1), T(0));
    }
    // Most rounds end some lanes' steps and nothing else; samples, finished and failed runs
    // get their own passes only when a lane has one.
    Bits sampled = 0, stop = (lane::bits(L.alive < T(0.5)) & active) | finished;
    each(ended, [&](std::size_t k) {
      ++sched.done[k];
      if (restart) return;
      if (--to_sample[k] == 0) sampled |= Bits(1) << k;
      if (sched.done[k] >= steps_lane[k]) stop |= Bits(1) << k;
    });
    if (sampled != 0 && !dense) {
      for (std::size_t k = 0; k < W; ++k) which[k] = (sampled >> k) & 1u;
      each(sampled, [&](std::size_t k) {
        to_sample[k] = clock.sample_every << sched.refine[k];
        when[k] = double(sched.done[k]) * dt_lane[k];
      });
      on_sample(when, which);
    }
    if (dense && ended != 0) {
      // a sample on a step's end is that end state (after its events); at the run's end,
      // those left within rounding of t_end too
      put(L.t, t_now);
      for (;;) {
        Bits due = 0;
        each(ended, [&](std::size_t k) {
          const bool at_end = restart ? ((finished >> k) & 1u) != 0 : sched.done[k] >= steps_lane[k];
          if (next_s[k] <= t_now[k] || (next_k[k] <= clock.samples && at_end)) due |= Bits(1) << k;
        });
        if (due == 0) break;
        take(due);
      }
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
    if (restart && refilled != 0) {  // a new run's grid starts at its own start
      const auto m = lane::from_bits<T>(refilled);
      anchor = lane::select(m, L.t, anchor);
      count = lane::select(m, T(0), count);
    }
    if (fresh != 0) {
      if (restart)
        begin_restart(fresh, refilled);
      else
        begin_steps(fresh);
    }
    if (refilled != 0) {  // the new runs' event values; the other lanes keep theirs
      if (dense) next_v = load(next_s);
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
