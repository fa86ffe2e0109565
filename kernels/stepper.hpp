#pragma once
/// One fixed step of length h for W lanes in lockstep (MODEL.md §6), as stages:
///
///   trial    RK4 over what is left of the step, feet held fixed
///   events   the event functions at the trial's end; each lane's earliest firing fraction
///   locate   lanes with an event move to it along the trial's cubic Hermite dense output
///   sample   (optional hook) dense output at sample times inside the sub-step, its feet
///   apply    detach / reattach / switch / touch at the located state; refresh event values
///   repeat   up to max_events times, then finish what is left with step-end events
///   checks   non-finite state (clause a: restore and freeze), |beta| > beta_max (clause d)
///
/// One pass of trial -> events -> locate -> apply is a round (`step_round`); lanes need not be
/// in the same step, so a driver can start a lane's next step while a neighbour finishes its
/// events (ensemble/driver.hpp). The event stage also yields the body's rates at the round's
/// end, which the next trial takes as its first RK4 stage.
///
/// With locate = false every event is handled at the step's end (first order; kept only to
/// compare against, MODEL.md §6). Lanes without an event take the whole step through the same
/// instructions; a fast path skips a stage only when no lane needs it.
#include <type_traits>

#include "kernels/body.hpp"
#include "kernels/control.hpp"

namespace podia {

/// How the stepper handles events. Shared by the lanes of a batch.
struct StepConfig {
  int max_events = 16;    ///< located events per lane per step before step-end handling
  bool locate = true;     ///< false: step-end events only (first order)
  bool hermite = true;    ///< cubic Hermite root for detach / switch (else secant)
  double beta_max = 0.5;  ///< tilt backstop, clause (d)
};

/// Sets up the event stage at the lane's current state: call once after the initial state is
/// built (and after any change made outside `step`).
template <class T, class Ter>
PODIA_HD inline void prime_events(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                  const Lanes<T>& lanes, const EventScratch<T>& ev) {
  for (int n = 0; n < feet; ++n) foot_amplitudes(p, n, f);
  event_values(p, feet, f, terrain, lanes.body, lanes.t, ev);
}

/// Applies, for every foot, the events whose fire fraction equals the lane's earliest.
/// `tilt` is cos_sin(lanes.body.beta).
template <class T, class M, class Ter, class Obs>
PODIA_HD inline void apply_located(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                   Lanes<T>& lanes, const CosSin<T>& tilt, const EventScratch<T>& ev,
                                   const M& has, const T& earliest, Obs& obs) {
  const T &cb = tilt.cos, &sb = tilt.sin;
  const auto live = has && (lanes.alive > T(0.5));
  for (int n = 0; n < feet; ++n) {
    const auto a = live && (ev.fracA[n] == earliest), b = live && (ev.fracB[n] == earliest),
               c = live && (ev.fracC[n] == earliest);
    if (lane::any(a || b || c)) apply_foot_events(p, n, feet, f, terrain, lanes, cb, sb, a, b, c, obs);
  }
}

/// Applies every event whose function is positive at the current state (step-end handling).
template <class T, class M, class Ter, class Obs>
PODIA_HD inline bool apply_pending(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                   Lanes<T>& lanes, const EventScratch<T>& ev, const M& lanes_mask,
                                   Obs& obs) {
  T cb, sb;
  sincos(lanes.body.beta, sb, cb);
  bool any_fired = false;
  for (int n = 0; n < feet; ++n) {
    const auto a = lanes_mask && (ev.gA[n] > T(0));
    const auto b = lanes_mask && (ev.gB[n] > T(0));
    const auto c = lanes_mask && (ev.gC[n] > T(0));
    if (lane::any(a || b || c)) {
      any_fired = true;
      apply_foot_events(p, n, feet, f, terrain, lanes, cb, sb, a, b, c, obs);
    }
  }
  return any_fired;
}

/// Where each lane is inside its current step: what is left of it, how many located event
/// rounds it has used, where it ends (exact), and the state it started from.
template <class T>
struct StepProgress {
  T rest;
  T rounds;
  T t_next;
  Body<T> start;
  Body<T> rates{};           ///< the body's rates at the current state, when `rates_known`
  bool rates_known = false;  ///< set whenever a round ends with the rates at its state in hand;
                             ///< cleared by a change of state outside the round (refill, revert)
};

/// What a round hands a sampling hook (`step_round`'s `smp`): the trial's dense output over
/// [t0, t0 + h], the cubic Hermite from (y0, k0) to (y1, k1), and the part of it this round's
/// sub-step covers, [t0, t1) for the lanes `live`. A located event's state lies on the same
/// interpolant, so a sample inside the sub-step is taken from it: the feet are the sub-step's
/// (its events are not applied yet). t1 is the sub-step's end, or the step's exact end t_next
/// where the step ends this round; a sample at t1 itself belongs to what follows (the next
/// sub-step at u = 0, or the step's end state: the driver takes it there, bit for bit).
template <class T, class M>
struct DenseSpan {
  const Body<T>& y0;  ///< state at t0, and its rates k0
  const Body<T>& k0;
  const Body<T>& y1;  ///< the trial's end (t0 + h), and its rates k1
  const Body<T>& k1;
  T h, t0, t1;
  M live;
  /// The interpolated state at time t (per lane), t in [t0, t1).
  PODIA_HD Body<T> at(const T& t) const { return hermite_state(y0, k0, y1, k1, h, (t - t0) / h); }
};

/// A sampling hook that samples nothing (`step`, and rounds without dense samples).
struct NoSampler {
  template <class T, class M>
  PODIA_HD void operator()(Lanes<T>&, const DenseSpan<T, M>&) {}
};

/// One round for every lane still inside a step (rest > 0): trial RK4 over what is left,
/// the event stage, a sub-step to the earliest event where a lane has one, and its events
/// applied; a lane that has used max_events rounds finishes its step with step-end events.
/// Returns the lanes whose step ended this round (clock snapped to t_next, checks done).
/// Lanes need not be in the same step: each lane's sequence of operations depends on it alone.
/// `smp(lanes, DenseSpan)` is called once per round, between the sub-step and its events, for
/// dense output (ensemble/driver.hpp); it may change `lanes` only if it restores them.
template <class T, class Ter, class Obs, class Smp>
PODIA_HD inline auto step_round(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                const StepConfig& cfg, Lanes<T>& lanes, const EventScratch<T>& ev,
                                StepProgress<T>& prog, Obs& obs, Smp& smp) {
  using S = lane::scalar_t<T>;
  const auto moving = (lanes.alive > T(0.5)) && (prog.rest > T(0));
  if (!lane::any(moving)) return moving;
  using M = std::remove_const_t<decltype(moving)>;
  const Body<T> y0 = lanes.body;  // the round's start: the dense output's first end
  const T t0 = lanes.t, h = prog.rest;
  const T located = T(S(cfg.locate ? cfg.max_events : 0));
  const auto exhausted = moving && (prog.rounds >= located);
  const bool locating = lane::any(moving && !exhausted);
  // trial (its first stage is known when the last round ended without events)
  Body<T> rates0 = prog.rates;
  CosSin<T> trial_tilt;
  const Body<T> trial =
      rk4(p, feet, f, lanes.body, prog.rest, &rates0, prog.rates_known, locating ? &trial_tilt : nullptr);
  prog.rates_known = false;
  if (!locating) {
    // every moving lane takes the trial and handles its events at the step's end
    lanes.body = select_body(moving, trial, lanes.body);
    lanes.t = lanes.t + lane::select(moving, prog.rest, T(0));
    prog.rest = lane::select(moving, T(0), prog.rest);
    event_values(p, feet, f, terrain, lanes.body, lanes.t, ev, &prog.rates);
    prog.rates_known = true;
    smp(lanes, DenseSpan<T, M>{y0, rates0, trial, prog.rates, h, t0, prog.t_next, moving});
  } else {
    // events
    Body<T> rates1;
    const T earliest = locate_events(p, feet, f, terrain, trial, trial_tilt, lanes.t + prog.rest, prog.rest,
                                     cfg.hermite, ev, rates1);
    const auto has = moving && !exhausted && (earliest <= T(1));
    if (!lane::any(has)) {  // fast path: nobody has an event in what is left
      lanes.body = select_body(moving, trial, lanes.body);
      lanes.t = lanes.t + lane::select(moving, prog.rest, T(0));
      prog.rest = lane::select(moving, T(0), prog.rest);
      // every lane now sits at its trial's end (a lane that did not move: trial == state)
      prog.rates = rates1;
      prog.rates_known = true;  // exhausted lanes' step-end events below recompute or clear it
      smp(lanes, DenseSpan<T, M>{y0, rates0, trial, rates1, h, t0, prog.t_next, moving});
    } else {
      // locate: the state at the event from the trial's dense output
      const T sub = lane::select(has, earliest * prog.rest, lane::select(moving, prog.rest, T(0)));
      const Body<T> at_event = hermite_state(lanes.body, rates0, trial, rates1, prog.rest, earliest);
      lanes.body = select_body(has, at_event, select_body(moving, trial, lanes.body));
      lanes.t = lanes.t + sub;
      prog.rest = prog.rest - sub;
      prog.rounds = prog.rounds + lane::select(has, T(1), T(0));
      // samples inside the sub-step, before its events
      smp(lanes, DenseSpan<T, M>{y0, rates0, trial, rates1, h, t0,
                                 lane::select(prog.rest == T(0), prog.t_next, lanes.t), moving});
      // apply (it moves no body); the refreshed event values bring the rates for the next
      // trial's first stage
      const CosSin<T> tilt = cos_sin(lanes.body.beta);
      apply_located(p, feet, f, terrain, lanes, tilt, ev, has, earliest, obs);
      prog.rest = lane::select(lanes.alive > T(0.5), prog.rest, T(0));
      event_values(p, feet, f, terrain, lanes.body, lanes.t, ev, &prog.rates, &tilt);
      prog.rates_known = true;
    }
  }
  if (lane::any(exhausted)) {  // step-end handling for lanes out of located rounds
    if (apply_pending(p, feet, f, terrain, lanes, ev, exhausted && (lanes.alive > T(0.5)), obs)) {
      event_values(p, feet, f, terrain, lanes.body, lanes.t, ev, &prog.rates);
      prog.rates_known = true;
    }
  }
  // checks, for the lanes whose step ended
  const auto ended = moving && (lanes.alive > T(0.5)) && (prog.rest == T(0));
  lanes.t = lane::select(ended, prog.t_next, lanes.t);
  const Body<T>& b = lanes.body;
  const auto bad = ended && !lane::finite(b.x + b.y + b.beta + b.vx + b.vy + b.w + b.W);
  const auto tilted = ended && !bad && (lane::abs(b.beta) > T(S(cfg.beta_max)));
  const auto first = (bad || tilted) && (lanes.fail == T(0));
  lanes.fail = lane::select(first, lane::select(bad, T(S(fail_nonfinite)), T(S(fail_tilt))), lanes.fail);
  lanes.fail_time = lane::select(first, prog.t_next, lanes.fail_time);
  lanes.alive = lane::select(bad || tilted, T(0), lanes.alive);
  lanes.body = select_body(bad, prog.start, lanes.body);
  prog.rates_known = prog.rates_known && !lane::any(bad);
  return ended;
}

/// A round without dense samples.
template <class T, class Ter, class Obs = NoObserver>
PODIA_HD inline auto step_round(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                const StepConfig& cfg, Lanes<T>& lanes, const EventScratch<T>& ev,
                                StepProgress<T>& prog, Obs& obs) {
  NoSampler none;
  return step_round(p, feet, f, terrain, cfg, lanes, ev, prog, obs, none);
}

/// Advances every live lane with h > 0 by one step of length h, ending at t_next (exact, so
/// clocks do not drift): rounds until no lane has anything left of the step.
template <class T, class Ter, class Obs = NoObserver>
PODIA_HD inline void step(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                          const StepConfig& cfg, Lanes<T>& lanes, const EventScratch<T>& ev, const T& h,
                          const T& t_next, Obs& obs) {
  const auto stepping = (lanes.alive > T(0.5)) && (h > T(0));
  if (!lane::any(stepping)) return;
  StepProgress<T> prog{lane::select(stepping, h, T(0)), T(0), t_next, lanes.body};
  while (lane::any((lanes.alive > T(0.5)) && (prog.rest > T(0))))
    step_round(p, feet, f, terrain, cfg, lanes, ev, prog, obs);
}

}  // namespace podia
