#pragma once
/// The kernel benchmarks for one lane type T, included by exactly one translation unit per
/// instruction set (kernel_<isa>.cpp, each compiled with its own flags, like ensemble/runner_*).
///
/// BM_Kernel<lane>/N: one batch per thread of W = width(T) crawl-preset instances with N feet,
/// each lane its own warmed start (bench_common.hpp), stepped with podia::step (located
/// events, dt = 1e-2), kSteps steps an iteration: every lane waits, each step, until the
/// batch's last event round is done (rounds = 1 + E, E the batch's event rounds per step).
/// A batch starts over from its warm state when its clock reaches kWarmTo or any lane fails.
///
/// BM_Asterias<lane>/N: BM_Kernel on the asterias scaling rule (bench_common.hpp
/// asterias_config) at N = 10, 100, 1000, with the counter s/foot-step (wall time per foot per
/// instance-step): the kernel's cost per foot as N grows, on gaits, not failures.
///
/// BM_Lanes<lane>/N: the kernel as the engine runs it: ensemble/driver.hpp `run_lanes` on one
/// batch, pipelined (a lane whose step ended starts its next one in the next round), refilled
/// from a pool of kPoolPerLane x W runs, each a warm start (shifted to t = 0) integrated for
/// kRunSteps steps (t = 5 -> 10 of the warm-up clock); the last runs drain as in a chunk.
/// inst_steps counts the steps the runs completed (a failed run stops counting).
///
/// Work per round (stepper.hpp step_round), per lane, all counted per foot and per body:
///   trial RK4       4 body_rates (3 when the last round had no event: k1 reused)
///   event stage     1 fused pass: body rates + event functions at the trial's end (locate_events)
///   event round     + Hermite dense output (per body), apply, 1 event_values pass
///                   + a crossing for each (foot, function) that fires in any lane
/// Counted, not estimated, in an untimed calibration run over the same work: CountingFlat
/// counts terrain.height calls (exactly one per foot per event pass: locate_events,
/// event_values, event_values_where), CalObserver counts event rounds (distinct values of
/// that counter at on_event), the feet with events in each, and each lane's own event times.
/// Then rounds R = passes - event rounds - refill passes - prime, and body_rates evaluations
/// = 4 R - (R - event rounds - refill passes) (k1 is reused after every event-free round that
/// no refill follows). podia::step starts each step fresh, so BM_Kernel never reuses k1.
///
/// Flops (adds + muls as written, per lane; div, sqrt, min/max/select apart; BENCHMARKS.md):
///   per foot:  body_rates 40 (1 div, 1 sqrt), fused rates+events 62 (1 div, 1 sqrt),
///              event_values 28 (1 div, 1 sqrt), crossing of a fired foot 76 (4 div)
///   per body:  body_rates 44 (sincos 34 + rates 10), RK4 combine + 3 advances 86, fused pass 44,
///              event round: Hermite 64 + apply's sincos 34 + event_values' sincos 34
///   (an fma counts 2. sincos is 34 when every lane's |beta| < pi/4, as in every timed run
///   here; 43 with the reduction.)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "ensemble/driver.hpp"
#include "kernels/instance.hpp"
#include "kernels/stepper.hpp"

namespace podia::bench {

inline constexpr int kSteps = 20;       ///< BM_Kernel: steps per benchmark iteration
inline constexpr int kRunSteps = 500;   ///< BM_Lanes: steps per run (t = 5 -> 10 of the warm-up)
inline constexpr int kPoolPerLane = 4;  ///< BM_Lanes: runs per lane per iteration

/// Flops per lane (adds + muls as written; see the header comment and BENCHMARKS.md).
namespace flops {
inline constexpr double rates_foot = 40, fused_foot = 62, values_foot = 28, crossing_foot = 76;
inline constexpr double rates_body = 44, rk4_body = 86, fused_body = 44, event_round_body = 64 + 34 + 34,
                        values_body = 34;
}  // namespace flops

/// FlatTerrain that counts event-function passes (calibration only, never timed).
struct CountingFlat {
  long* calls;
  template <class T>
  T height(const T&) const {
    ++*calls;
    return T(0);
  }
  template <class T>
  T ray(const T& px, const T& py, const T& ux, const T& uy, const T& reach) const {
    return FlatTerrain{}.ray(px, py, ux, uy, reach);
  }
};

/// Counts event rounds (a round's events are applied between two event passes, so the pass
/// counter identifies the round), the feet with an event in each round, and, per lane, the
/// distinct times at which its events fire (its own event rounds).
template <class T>
struct CalObserver {
  using S = lane::scalar_t<T>;
  static constexpr std::size_t W = lane::width<T>;
  const long* calls;
  long at = -1;
  long event_rounds = 0, fired_feet = 0, lane_rounds = 0;
  std::vector<char> seen;
  S last[W];
  CalObserver(const long* c, int feet) : calls(c), seen(std::size_t(feet), 0) {
    std::fill(last, last + W, S(-1));
  }
  template <class M>
  void on_event(const M& m, int n, EventKind, const T& t) {
    if (!lane::any(m)) return;
    if (*calls != at) {
      at = *calls;
      ++event_rounds;
      std::fill(seen.begin(), seen.end(), 0);
    }
    if (!seen[std::size_t(n)]) {
      seen[std::size_t(n)] = 1;
      ++fired_feet;
    }
    for (std::size_t k = 0; k < W; ++k) {
      bool fired;
      if constexpr (W == 1)
        fired = m;
      else
        fired = lane::get(lane::select(m, T(1), T(0)), k) != S(0);
      const S tk = lane::get(t, k);
      if (fired && tk != last[k]) {
        last[k] = tk;
        ++lane_rounds;
      }
    }
  }
};

/// Work counted in a calibration run, per instance-step (per lane; a round runs on all W).
struct Work {
  double rounds = 0, event_rounds = 0, rates = 0, values = 0, fired_feet = 0, lane_rounds = 0;
  double flops(int N) const {
    using namespace flops;
    return N * (rates_foot * rates + fused_foot * rounds + values_foot * values +
                crossing_foot * fired_feet / N) +
           rates_body * rates + (rk4_body + fused_body) * rounds + event_round_body * event_rounds +
           values_body * (values - event_rounds);
  }
  double foot_evals(int N) const { return N * (rates + rounds + values); }
};

template <class T>
struct KernelBatch {
  using S = lane::scalar_t<T>;
  static constexpr std::size_t W = lane::width<T>;
  int feet;
  RunConfig cfg;
  LaneParams<T> p;
  BatchStorage<T> snap;  ///< the warm state every restart goes back to

  explicit KernelBatch(int N, bool asterias = false)
      : feet(N), cfg(asterias ? asterias_config(N) : crawl_config(N)), snap(N) {
    const auto& warm = asterias ? asterias_warm_states(N) : warm_states(N);
    const Model* models[W];
    for (std::size_t k = 0; k < W; ++k) {
      models[k] = &cfg.model;
      pack(snap, k, warm[k % warm.size()]);
    }
    p = load_params<T>(models);
    prime_events(p, N, snap.view(), FlatTerrain{}, snap.lanes, snap.scratch());
  }
  bool finished(const BatchStorage<T>& b) const {
    const T end = T(S(kWarmTo - 0.5 * kDt));
    return !lane::all(b.lanes.alive > T(0.5)) || lane::any(b.lanes.t > end);
  }
  template <class Ter, class Obs>
  void steps(BatchStorage<T>& b, const Ter& ter, int n, Obs& obs) const {
    const Feet<T> f = b.view();
    const EventScratch<T> ev = b.scratch();
    const T h = T(S(kDt));
    const StepConfig sc = step_config(cfg, analysis::Rule{});
    for (int i = 0; i < n; ++i) step(p, feet, f, ter, sc, b.lanes, ev, h, b.lanes.t + h, obs);
  }
};

inline void set_counters(benchmark::State& st, double inst_steps, int N, const Work& w) {
  st.counters["inst_steps/s"] = benchmark::Counter(inst_steps, benchmark::Counter::kIsRate);
  st.counters["foot_evals/s"] = benchmark::Counter(inst_steps * w.foot_evals(N), benchmark::Counter::kIsRate);
  st.counters["flop/s"] = benchmark::Counter(inst_steps * w.flops(N), benchmark::Counter::kIsRate);
  st.counters["rounds/step"] = benchmark::Counter(w.rounds, benchmark::Counter::kAvgThreads);
  st.counters["ev_rounds/step"] = benchmark::Counter(w.event_rounds, benchmark::Counter::kAvgThreads);
  st.counters["lane_rounds/step"] = benchmark::Counter(w.lane_rounds, benchmark::Counter::kAvgThreads);
  st.counters["rates/step"] = benchmark::Counter(w.rates, benchmark::Counter::kAvgThreads);
  st.counters["flop/step"] = benchmark::Counter(w.flops(N), benchmark::Counter::kAvgThreads);
}

template <class T, bool Asterias = false>
void BM_Kernel(benchmark::State& st) {
  constexpr std::size_t W = lane::width<T>;
  const int N = int(st.range(0));
  const KernelBatch<T> kb(N, Asterias);
  // calibration: count passes and rounds over 100 steps from the warm state
  Work w;
  {
    BatchStorage<T> b = kb.snap;
    long calls = 0;
    CalObserver<T> obs(&calls, N);
    const int n = 100;
    kb.steps(b, CountingFlat{&calls}, n, obs);
    const double passes = double(calls) / double(N) / n;  // = R + E: fused passes + event_values
    w.event_rounds = double(obs.event_rounds) / n;
    w.rounds = passes - w.event_rounds;
    w.rates = 4 * w.rounds;  // podia::step starts every step without known rates
    w.values = w.event_rounds;
    w.fired_feet = double(obs.fired_feet) / n;
    w.lane_rounds = 1.0 + double(obs.lane_rounds) / double(W) / n;
  }
  BatchStorage<T> b = kb.snap;
  NoObserver obs;
  const FlatTerrain ter;
  long restarts = 0;
  for (auto _ : st) {
    kb.steps(b, ter, kSteps, obs);
    if (kb.finished(b)) {
      st.PauseTiming();
      b = kb.snap;
      ++restarts;
      st.ResumeTiming();
    }
  }
  set_counters(st, double(st.iterations()) * kSteps * double(W), N, w);
  st.counters["restarts"] = double(restarts);
  // the cost of one foot for one step: wall time / (instance-steps x N)
  st.counters["s/foot-step"] = benchmark::Counter(double(st.iterations()) * kSteps * double(W) * N,
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// A pool of runs for BM_Lanes: the warm states moved to t = 0 (clock and recovery times
/// shifted together, so the dynamics are the warm run's), since run_lanes counts a refilled
/// lane's steps from 0.
inline std::vector<Instance> lane_pool(int N) {
  std::vector<Instance> pool = warm_states(N);
  for (Instance& s : pool) {
    for (double& r : s.ready) r -= s.t;
    s.t = 0;
  }
  return pool;
}

template <class T>
struct LanesBatch {
  static constexpr std::size_t W = lane::width<T>;
  int feet;
  RunConfig cfg;
  std::vector<Instance> pool;
  LaneParams<T> p;
  Clock clock;
  explicit LanesBatch(int N, bool locate = true) : feet(N), cfg(crawl_config(N)), pool(lane_pool(N)) {
    cfg.events = locate ? EventsMode::located : EventsMode::step_end;
    const Model* models[W];
    for (std::size_t k = 0; k < W; ++k) models[k] = &cfg.model;
    p = load_params<T>(models);
    clock.dt = kDt;
    clock.steps = kRunSteps;
    clock.sample_every = kRunSteps;
  }
  /// Runs kPoolPerLane x W runs through one batch; returns the instance-steps done.
  /// `on_refill` is called when a lane is refilled (before run_lanes' event_values_where).
  template <class Ter, class Obs, class Refill>
  long run(BatchStorage<T>& b, const Ter& ter, Obs& obs, Refill&& on_refill) const {
    LaneSchedule<W> sched;
    std::size_t next = 0;
    for (std::size_t k = 0; k < W; ++k, ++next) {
      pack(b, k, pool[next % pool.size()]);
      sched.active[k] = true;
    }
    const std::size_t total = kPoolPerLane * W;
    long steps = 0;
    LaneParams<T> lp = p;
    run_lanes(
        lp, b, ter, step_config(cfg, analysis::Rule{}), clock, sched, obs, [](const double*, const bool*) {},
        [&](std::size_t k) {
          steps += long(sched.done[k]);
          if (next >= total) return false;
          pack(b, k, pool[next++ % pool.size()]);
          on_refill();
          return true;
        });
    return steps;
  }
};

template <class T>
void BM_Lanes(benchmark::State& st) {
  constexpr std::size_t W = lane::width<T>;
  const int N = int(st.range(0));
  const LanesBatch<T> lb(N);
  BatchStorage<T> b(N);
  Work w;
  {
    long calls = 0, refill_passes = 0, last_refill = -1;
    CalObserver<T> obs(&calls, N);
    const double S = double(lb.run(b, CountingFlat{&calls}, obs, [&] {
      if (calls != last_refill) {  // one event_values_where pass per round with refills
        last_refill = calls;
        ++refill_passes;
      }
    }));
    const double passes = double(calls) / double(N);
    const double R = passes - double(obs.event_rounds) - double(refill_passes) - 1.0;  // 1: prime_events
    const double reused = std::max(0.0, R - double(obs.event_rounds) - double(refill_passes));
    w.rounds = R / S;
    w.event_rounds = double(obs.event_rounds) / S;
    w.rates = (4 * R - reused) / S;
    w.values = double(obs.event_rounds + refill_passes + 1) / S;
    w.fired_feet = double(obs.fired_feet) / S;
    w.lane_rounds = 1.0 + double(obs.lane_rounds) / S;  // rounds a lane needs alone, per step
    w.rounds *= double(W);  // batch rounds per instance-step x W = lane-rounds per instance-step
    w.event_rounds *= double(W);
    w.rates *= double(W);
    w.values *= double(W);
    w.fired_feet *= double(W);
  }
  NoObserver obs;
  const FlatTerrain ter;
  double inst_steps = 0;
  for (auto _ : st) inst_steps += double(lb.run(b, ter, obs, [] {}));
  set_counters(st, inst_steps, N, w);
}

/// BM_LanesStepEnd<lane>/N: BM_Lanes with `events = "step-end"`, the scheme of the Odeint peer
/// (every event handled at the end of its step; podia and the peer agree to rounding, main()'s
/// check): the same work per step as BM_Odeint, in lockstep lanes.
template <class T>
void BM_LanesStepEnd(benchmark::State& st) {
  const int N = int(st.range(0));
  const LanesBatch<T> lb(N, false);
  BatchStorage<T> b(N);
  NoObserver obs;
  const FlatTerrain ter;
  double inst_steps = 0;
  for (auto _ : st) inst_steps += double(lb.run(b, ter, obs, [] {}));
  st.counters["inst_steps/s"] = benchmark::Counter(inst_steps, benchmark::Counter::kIsRate);
}

/// One stage alone, N = 10: the RK4 of the trial step (4 body_rates) or the event stage
/// (locate_events: event functions at the trial's end and their crossings), per instance.
template <class T, bool Locate>
void BM_Stage(benchmark::State& st) {
  constexpr std::size_t W = lane::width<T>;
  using S = lane::scalar_t<T>;
  const int N = int(st.range(0));
  const KernelBatch<T> kb(N);
  BatchStorage<T> b = kb.snap;
  const Feet<T> f = b.view();
  const EventScratch<T> ev = b.scratch();
  const T h = T(S(kDt));
  const Body<T> s0 = b.lanes.body;
  const Body<T> s1 = rk4(kb.p, N, f, s0, h);
  for (auto _ : st) {
    for (int i = 0; i < kSteps; ++i) {
      if constexpr (Locate) {
        // the end values are written back as the next start values: re-prime to keep them fixed
        Body<T> rates1;  // the stage also gives the body's rates at the trial's end
        T e = locate_events(kb.p, N, f, FlatTerrain{}, s1, cos_sin(s1.beta), b.lanes.t + h, h,
                            step_config(kb.cfg, analysis::Rule{}).hermite, ev, rates1);
        benchmark::DoNotOptimize(e);
        benchmark::DoNotOptimize(rates1);
        event_values(kb.p, N, f, FlatTerrain{}, s0, b.lanes.t, ev);
      } else {
        Body<T> r = rk4(kb.p, N, f, s0, h);
        benchmark::DoNotOptimize(r);
      }
    }
  }
  st.counters["inst_stages/s"] =
      benchmark::Counter(double(st.iterations()) * kSteps * double(W), benchmark::Counter::kIsRate);
}

/// Registers BM_Kernel, BM_Lanes and BM_Stage for lane type T under the name `lane`.
/// Rates are wall-clock (UseRealTime; with 2 threads, the sum over both threads per second).
template <class T>
void register_kernel(const std::string& lane) {
  auto* k = benchmark::RegisterBenchmark(("BM_Kernel<" + lane + ">").c_str(), BM_Kernel<T>);
  k->Arg(2)->Arg(10)->Arg(100)->Arg(1000)->Threads(1)->Threads(2)->UseRealTime()->Unit(
      benchmark::kMicrosecond);
  // BM_Asterias: BM_Kernel under the asterias scaling rule (F_max = mg / (0.1 N), k_p = d = 10 / N,
  // D = 10), so that every N crawls: the cost per foot-step at N = 10, 100, 1000 (BENCHMARKS.md)
  benchmark::RegisterBenchmark(("BM_Asterias<" + lane + ">").c_str(), BM_Kernel<T, true>)
      ->Arg(10)
      ->Arg(100)
      ->Arg(1000)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
  auto* l = benchmark::RegisterBenchmark(("BM_Lanes<" + lane + ">").c_str(), BM_Lanes<T>);
  l->Arg(2)->Arg(10)->Arg(100)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_LanesStepEnd<" + lane + ">").c_str(), BM_LanesStepEnd<T>)
      ->Arg(2)
      ->Arg(10)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_Stage<" + lane + ">/rk4").c_str(), BM_Stage<T, false>)
      ->Arg(10)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_Stage<" + lane + ">/locate+values").c_str(), BM_Stage<T, true>)
      ->Arg(10)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace podia::bench

/// Defines register_kernel_<NAME>() for the double and float lanes of one instruction set.
#define PODIA_BENCH_KERNELS(NAME, DOUBLE_LANE, FLOAT_LANE) \
  namespace podia::bench {                                 \
  void register_kernel_##NAME() {                          \
    register_kernel<DOUBLE_LANE>("double," #NAME);         \
    register_kernel<FLOAT_LANE>("float," #NAME);           \
  }                                                        \
  }
