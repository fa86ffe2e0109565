#pragma once
/// The kernel benchmarks for one lane type T, included by exactly one translation unit per
/// instruction set (kernel_<isa>.cpp, each compiled with its own flags, like ensemble/runner_*).
///
/// BM_Kernel<lane>/N: one batch per thread of W = width(T) crawl-preset instances with N feet,
/// each lane its own warmed start (bench_common.hpp), stepped with podia::step (located
/// events, dt = 1e-2), kSteps steps an iteration. A batch starts over from its warm state when
/// its clock reaches kWarmTo or any lane fails, so every timed lane-step is a live one.
///
/// What a step costs, counted (not estimated) in an untimed calibration pass over the same
/// steps: FlatTerrain::height is called exactly once per foot per event-function pass
/// (locate_events or event_values), so a terrain that counts those calls gives the passes.
/// Per batch-step, with E = located-event rounds (iterations of step's loop beyond the first):
///   RK4 passes    = 1 + 2E   (trial; per round: the sub-step to the event and the new trial)
///   event passes  = 1 + 2E   (locate_events; per round: event_values after apply, locate again)
///   foot-evaluations = N (4 (1 + 2E) + (1 + 2E)) = 5 N (1 + 2E)    (4 RK4 stages + 1 event eval)
/// (the rare step-end tail after max_events rounds, and apply_pending's re-evaluation, are
/// left out). Lanes in lockstep all execute every round, so E is the batch's rounds; the
/// per-lane rounds (distinct event times of a lane in a step) are reported beside it: their
/// ratio is the lockstep waste.
///
/// Flops (adds + muls; div, sqrt and selects counted apart, see BENCHMARKS.md):
///   body_rates, per foot:     43 flops, 1 div, 1 sqrt
///   foot_events, per foot:    28 flops, 1 div, 1 sqrt
///   locate crossings, per foot: 144 flops, 8 div   (two 2-iteration Hermite roots, three secants)
///   step, per foot: (1 + E)(4 * 43 + 28 + 144) + E (4 * 43 + 28) = 344 + 544 E flops
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "bench/bench_common.hpp"
#include "kernels/instance.hpp"
#include "kernels/stepper.hpp"

namespace podia::bench {

inline constexpr int kSteps = 20;  ///< steps per benchmark iteration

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

/// Counts, per lane, the distinct times at which the lane's events fire: its own rounds.
template <class T>
struct RoundObserver {
  using S = lane::scalar_t<T>;
  static constexpr std::size_t W = lane::width<T>;
  S last[W];
  long rounds = 0;
  RoundObserver() { std::fill(last, last + W, S(-1)); }
  template <class M>
  void on_event(const M& m, int, EventKind, const T& t) {
    for (std::size_t k = 0; k < W; ++k) {
      bool fired;
      if constexpr (W == 1) fired = m;
      else fired = lane::get(lane::select(m, T(1), T(0)), k) != S(0);
      const S tk = lane::get(t, k);
      if (fired && tk != last[k]) {
        last[k] = tk;
        ++rounds;
      }
    }
  }
};

template <class T>
struct KernelBatch {
  using S = lane::scalar_t<T>;
  static constexpr std::size_t W = lane::width<T>;
  int feet;
  RunConfig cfg;
  LaneParams<T> p;
  BatchStorage<T> snap;  ///< the warm state every restart goes back to

  explicit KernelBatch(int N) : feet(N), cfg(crawl_config(N)), snap(N) {
    const auto& warm = warm_states(N);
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
    for (int i = 0; i < n; ++i) step(p, feet, f, ter, cfg.step, b.lanes, ev, h, b.lanes.t + h, obs);
  }
};

template <class T>
void BM_Kernel(benchmark::State& st) {
  constexpr std::size_t W = lane::width<T>;
  const int N = int(st.range(0));
  const KernelBatch<T> kb(N);
  // calibration: count event passes and rounds over 100 steps from the warm state
  double rounds_per_step, lane_rounds_per_step;
  {
    BatchStorage<T> b = kb.snap;
    long calls = 0;
    RoundObserver<T> obs;
    const int n = 100;
    kb.steps(b, CountingFlat{&calls}, n, obs);
    const double passes = double(calls) / double(N) / n;  // event passes per batch-step
    rounds_per_step = (passes - 1.0) / 2.0;
    lane_rounds_per_step = double(obs.rounds) / double(W) / n;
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
  const double inst_steps = double(st.iterations()) * kSteps * double(W);
  st.counters["inst_steps/s"] = benchmark::Counter(inst_steps, benchmark::Counter::kIsRate);
  st.counters["foot_evals/s"] =
      benchmark::Counter(inst_steps * 5.0 * N * (1.0 + 2.0 * rounds_per_step), benchmark::Counter::kIsRate);
  st.counters["flop/s"] =
      benchmark::Counter(inst_steps * N * (344.0 + 544.0 * rounds_per_step), benchmark::Counter::kIsRate);
  st.counters["rounds/step"] = benchmark::Counter(rounds_per_step, benchmark::Counter::kAvgThreads);
  st.counters["lane_rounds/step"] = benchmark::Counter(lane_rounds_per_step, benchmark::Counter::kAvgThreads);
  st.counters["restarts"] = double(restarts);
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
        T e = locate_events(kb.p, N, f, FlatTerrain{}, s1, b.lanes.t + h, h, kb.cfg.step.hermite, ev, rates1);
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

/// Registers BM_Kernel and BM_Stage for lane type T under the name `lane`.
/// Rates are per CPU second (process CPU time / threads, MeasureProcessCPUTime): on a shared,
/// loaded machine that is the rate each thread gets while it runs; wall time is printed beside.
template <class T>
void register_kernel(const std::string& lane) {
  auto* k = benchmark::RegisterBenchmark(("BM_Kernel<" + lane + ">").c_str(), BM_Kernel<T>);
  k->Arg(2)->Arg(10)->Arg(100)->Arg(1000)->Threads(1)->Threads(2)->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_Stage<" + lane + ">/rk4").c_str(), BM_Stage<T, false>)
      ->Arg(10)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("BM_Stage<" + lane + ">/locate+values").c_str(), BM_Stage<T, true>)
      ->Arg(10)->Unit(benchmark::kMicrosecond);
}

}  // namespace podia::bench

/// Defines register_kernel_<NAME>() for the double and float lanes of one instruction set.
#define PODIA_BENCH_KERNELS(NAME, DOUBLE_LANE, FLOAT_LANE)                 \
  namespace podia::bench {                                                 \
  void register_kernel_##NAME() {                                          \
    register_kernel<DOUBLE_LANE>("double," #NAME);                         \
    register_kernel<FLOAT_LANE>("float," #NAME);                           \
  }                                                                        \
  }
