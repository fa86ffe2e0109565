#pragma once
/// One fixed step of length h for W lanes in lockstep (docs/model.md §6), as stages:
///
///   trial    ETDRK4 (or classical RK4) over what is left of the step, feet held fixed
///   events   the event functions at the trial's end; each lane's earliest firing fraction
///            (with kinks located, also where a foot's force profile Phi breaks: the
///            sub-step then ends there and changes nothing, so every trial is smooth)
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
/// compare against, docs/model.md §6). Lanes without an event take the whole step through the same
/// instructions; a fast path skips a stage only when no lane needs it.
#include <type_traits>

#include "kernels/body.hpp"
#include "kernels/control.hpp"

namespace podia {

/// The integrator of a trial sub-step (docs/model.md "Scheme").
enum class Scheme {
  etd4,  ///< ETDRK4: the linear damping exactly, the rest fourth order (`etd4`)
  rk4,   ///< classical RK4 (`rk4`); explicit in the damping, so dt < 2.78 mu / c
};

/// How the stepper handles events. Shared by the lanes of a batch.
struct StepConfig {
  int max_events = 16;           ///< located events per lane per step before step-end handling
  bool locate = true;            ///< false: step-end events only (first order)
  bool hermite = true;           ///< cubic Hermite root for detach / switch (else secant)
  double beta_max = 0.5;         ///< tilt backstop, clause (d)
  Scheme scheme = Scheme::etd4;  ///< the trial's integrator
  bool kinks = true;             ///< locate Phi's kinks (with `locate`): sub-steps end there
  bool report_kinks = false;     ///< hand located kinks to the observer (EventKind::kink)
  /// With `locate`: a step that reaches a located event ends there, and the driver starts the
  /// next full step at the event (ensemble/driver.hpp); false: steps stay on the grid k dt, the
  /// rest of a step after an event a sub-step of its own (`step` always does this).
  bool restart = false;
};

/// Sets up the event stage at the lane's current state: call once after the initial state is
/// built (and after any change made outside `step`).
template <class T, class Ter>
PODIA_HD inline void prime_events(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                  const Lanes<T>& lanes, const EventScratch<T>& ev) {
  for (int n = 0; n < feet; ++n) foot_amplitudes(p, n, f);
  event_values(p, feet, f, terrain, lanes.body, lanes.t, ev);
}

/// Applies, for every foot, the events whose fire fraction equals the lane's earliest. A kink
/// changes nothing; with `report_kinks` the observer hears of it.
/// `tilt` is cos_sin(lanes.body.beta).
template <class T, class M, class Ter, class Obs>
PODIA_HD inline void apply_located(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                   Lanes<T>& lanes, const CosSin<T>& tilt, const EventScratch<T>& ev,
                                   const M& has, const T& earliest, Obs& obs, bool report_kinks = false) {
  const T &cb = tilt.cos, &sb = tilt.sin;
  const auto live = has && (lanes.alive > T(0.5));
  for (int n = 0; n < feet; ++n) {
    if (report_kinks)
      obs.on_event(live && ((ev.fracKe[n] == earliest) || (ev.fracKp[n] == earliest)), n, EventKind::kink,
                   lanes.t);
    const auto a = live && (ev.fracA[n] == earliest), b = live && (ev.fracB[n] == earliest),
               c = live && (ev.fracC[n] == earliest);
    const auto d = p.grip ? live && (ev.fracD[n] == earliest) : live && !live,
               g = p.grip ? live && (ev.fracF[n] == earliest) : live && !live;
    if (lane::any(a || b || c || d || g))
      apply_foot_events(p, n, feet, f, terrain, lanes, cb, sb, a, b, c, d, g, obs);
  }
}

/// Applies every event whose function is positive at the current state (step-end handling);
/// returns the lanes that had one.
template <class T, class M, class Ter, class Obs>
PODIA_HD inline M apply_pending(const LaneParams<T>& p, int feet, const Feet<T>& f, const Ter& terrain,
                                Lanes<T>& lanes, const EventScratch<T>& ev, const M& lanes_mask, Obs& obs) {
  T cb, sb;
  sincos(lanes.body.beta, sb, cb);
  M fired = lanes_mask && !lanes_mask;
  for (int n = 0; n < feet; ++n) {
    const auto a = lanes_mask && (ev.gA[n] > T(0));
    const auto b = lanes_mask && (ev.gB[n] > T(0));
    const auto c = lanes_mask && (ev.gC[n] > T(0));
    const auto d = p.grip ? lanes_mask && (ev.gD[n] > T(0)) : lanes_mask && !lanes_mask;
    const auto g = p.grip ? lanes_mask && (ev.gF[n] > T(0)) : lanes_mask && !lanes_mask;
    if (lane::any(a || b || c || d || g)) {
      fired = fired || a || b || c || d || g;
      apply_foot_events(p, n, feet, f, terrain, lanes, cb, sb, a, b, c, d, g, obs);
    }
  }
  return fired;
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
  /// ETDRK4's coefficients for the step length `coeffs_h` and the damping `coeffs_lambda`
  /// per lane, kept from the last full step (a lane's first round): the next full step of a
  /// lane with the same constants reuses them (the same bits as recomputing them).
  EtdCoeffs<T> coeffs{};
  T coeffs_h = T(-1);
  Damping<T> coeffs_lambda{T(-1), T(-1), T(-1)};
  /// With `StepConfig::restart`: the time at which the lane's budget of located rounds is
  /// renewed (a full dt after the last renewal; the driver keeps it).
  T window = T(0);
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

template <class T, class M>
PODIA_HDI inline EtdBlock<T> select_block(const M& m, const EtdBlock<T>& a, const EtdBlock<T>& b) {
  auto s = [&](const T& x, const T& y) { return lane::select(m, x, y); };
  return {s(a.e2, b.e2),   s(a.hv2, b.hv2), s(a.hg2, b.hg2), s(a.e, b.e),     s(a.hv, b.hv), s(a.vu, b.vu),
          s(a.vab, b.vab), s(a.vc, b.vc),   s(a.qu, b.qu),   s(a.qab, b.qab), s(a.qc, b.qc)};
}

/// ETDRK4's coefficients for steps of length h (per lane), from the cache where every moving
/// lane's h and damping match it; else computed, and kept for the lanes in their first round.
template <class T, class M>
PODIA_HD inline EtdCoeffs<T> step_coeffs(const LaneParams<T>& p, const T& h, const M& moving,
                                         StepProgress<T>& prog) {
  const Damping<T> d = damping_of(p);
  const auto same = (h == prog.coeffs_h) && (d.x == prog.coeffs_lambda.x) && (d.y == prog.coeffs_lambda.y) &&
                    (d.b == prog.coeffs_lambda.b);
  if (lane::all(same || !moving)) return prog.coeffs;
  const EtdCoeffs<T> c = etd_coeffs(p, h);
  const auto keep = moving && (prog.rounds == T(0));
  if (lane::any(keep)) {
    prog.coeffs = {select_block(keep, c.x, prog.coeffs.x), select_block(keep, c.y, prog.coeffs.y),
                   select_block(keep, c.b, prog.coeffs.b)};
    prog.coeffs_h = lane::select(keep, h, prog.coeffs_h);
    prog.coeffs_lambda = {lane::select(keep, d.x, prog.coeffs_lambda.x),
                          lane::select(keep, d.y, prog.coeffs_lambda.y),
                          lane::select(keep, d.b, prog.coeffs_lambda.b)};
  }
  return c;
}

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
  T kink_at = T(-1);  // where a lane's sub-step ended at an event this round (-1: none)
  // each foot held on its piece of Phi through the trial (kinks located), or on Phi as written
  const bool pieces = cfg.kinks && cfg.locate;
  const CosSin<T>* const no_tilt = nullptr;
  const T* const no_kink = nullptr;
  for (int n = 0; n < feet; ++n) f.seg[n] = pieces ? kink_piece(ev.gKe[n], ev.gKp[n]) : T(0);
  // trial (its first stage is known when the last round ended without events)
  Body<T> rates0 = prog.rates;
  CosSin<T> trial_tilt;
  CosSin<T>* const tilt_out = locating ? &trial_tilt : nullptr;
  const Body<T> trial = cfg.scheme == Scheme::rk4
                            ? rk4(p, feet, f, lanes.body, prog.rest, &rates0, prog.rates_known, tilt_out)
                            : etd4(p, feet, f, lanes.body, prog.rest, step_coeffs(p, prog.rest, moving, prog),
                                   &rates0, prog.rates_known, tilt_out);
  prog.rates_known = false;
  if (!locating) {
    // every moving lane takes the trial and handles its events at the step's end
    lanes.body = select_body(moving, trial, lanes.body);
    lanes.t = lanes.t + lane::select(moving, prog.rest, T(0));
    prog.rest = lane::select(moving, T(0), prog.rest);
    // on the trial's pieces, as the event stage of a locating round leaves an exhausted lane: its
    // dense samples must not depend on whether a neighbour locates (the step-end handling
    // below moves the feet to their new pieces either way)
    event_values(p, feet, f, terrain, lanes.body, lanes.t, ev, &prog.rates);
    prog.rates_known = true;
    smp(lanes, DenseSpan<T, M>{y0, rates0, trial, prog.rates, h, t0, prog.t_next, moving});
  } else {
    // events
    Body<T> rates1;
    const T earliest = locate_events(p, feet, f, terrain, trial, trial_tilt, lanes.t + prog.rest, prog.rest,
                                     cfg.hermite, ev, rates1, pieces);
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
      if (cfg.restart) {  // the step ends at its event: the driver starts the next one there
        const auto cut = has && (prog.rest > T(0));
        prog.t_next = lane::select(cut, lanes.t, prog.t_next);
        prog.rest = lane::select(cut, T(0), prog.rest);
      }
      // samples inside the sub-step, before its events
      smp(lanes, DenseSpan<T, M>{y0, rates0, trial, rates1, h, t0,
                                 lane::select(prog.rest == T(0), prog.t_next, lanes.t), moving});
      // apply (it moves no body); the refreshed event values bring the rates for the next
      // trial's first stage
      const CosSin<T> tilt = cos_sin(lanes.body.beta);
      apply_located(p, feet, f, terrain, lanes, tilt, ev, has, earliest, obs, pieces && cfg.report_kinks);
      prog.rest = lane::select(lanes.alive > T(0.5), prog.rest, T(0));
      kink_at = lane::select(has, earliest, T(-1));
      event_values(p, feet, f, terrain, lanes.body, lanes.t, ev, &prog.rates, &tilt,
                   pieces ? &kink_at : no_kink, pieces);
      prog.rates_known = true;
    }
  }
  if (lane::any(exhausted)) {  // step-end handling for lanes out of located rounds
    // (with pieces, an exhausted lane may have crossed a kink unlocated: its pieces, and so
    // the rates handed on, are refreshed then too; a located kink keeps its far side)
    const M late = apply_pending(p, feet, f, terrain, lanes, ev, exhausted && (lanes.alive > T(0.5)), obs);
    // with located events, a step whose events outran max_events: counted (first order there)
    if (cfg.locate && lane::any(late)) obs.on_event(late, -1, EventKind::capped, lanes.t);
    if (lane::any(late) || pieces) {
      event_values(p, feet, f, terrain, lanes.body, lanes.t, ev, &prog.rates, no_tilt,
                   pieces ? &kink_at : no_kink, pieces);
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
  StepConfig grid = cfg;
  grid.restart = false;  // the whole step, whatever its events
  StepProgress<T> prog{lane::select(stepping, h, T(0)), T(0), t_next, lanes.body};
  while (lane::any((lanes.alive > T(0.5)) && (prog.rest > T(0))))
    step_round(p, feet, f, terrain, grid, lanes, ev, prog, obs);
}

}  // namespace podia
