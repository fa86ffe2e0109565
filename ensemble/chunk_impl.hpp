#pragma once
/// The body of a chunk for one lane type T: included by exactly one translation unit per
/// instruction set. Only lane-vector code is instantiated here (see engine.hpp).
#include <cmath>
#include <variant>

#include "ensemble/driver.hpp"
#include "ensemble/engine.hpp"

namespace podia::detail {

/// Forwards kernel events to the runs' accumulators (only attach/detach matter to them).
template <class T>
struct AccumulatorObserver {
  analysis::RunAccumulator* acc;
  const int* lane_run;  ///< run index of each lane (-1 for padding)
  template <class M>
  void on_event(const M& m, int foot, EventKind kind, const T& t) {
    if (kind != EventKind::attach && kind != EventKind::detach) return;
    if (!lane::any(m)) return;
    using S = lane::scalar_t<T>;
    constexpr std::size_t W = lane::width<T>;
    alignas(64) S fired[W], when[W];
    if constexpr (W == 1) {
      fired[0] = m ? S(1) : S(0);
      when[0] = t;
    } else {
      lane::select(m, T(1), T(0)).store_aligned(fired);
      t.store_aligned(when);
    }
    for (std::size_t k = 0; k < W; ++k)
      if (fired[k] != S(0) && lane_run[k] >= 0) acc[lane_run[k]].event(double(when[k]), foot, kind);
  }
};

/// Integrates a chunk's runs W lanes at a time; a lane whose run finishes or fails takes the
/// next run of the chunk at once, so short (failed) runs leave no lane idle.
template <class T>
void run_chunk(const ChunkJob& job) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  const EngineConfig& cfg = *job.cfg;
  const int N = cfg.feet;
  const Clock clock{cfg.dt, std::llround(cfg.t_end / cfg.dt),
                    std::max<std::int64_t>(1, std::llround(cfg.windows.sample_dt / cfg.dt))};
  BatchStorage<T> b(N);
  LaneSchedule<W> sched;
  int lane_run[W];
  const Model* models[W];
  int next = 0;
  // Puts the chunk's next run into lane k (false when none is left).
  auto fill = [&](std::size_t k) {
    if (next >= job.runs) {
      lane_run[k] = -1;
      return false;
    }
    const int run = job.order[next++];
    lane_run[k] = run;
    models[k] = &job.models[run];
    sched.refine[k] = job.refine[run];
    pack(b, k, job.initial[run]);
    return true;
  };
  for (std::size_t k = 0; k < W; ++k) {
    sched.active[k] = fill(k);
    if (!sched.active[k]) {  // padding: a valid state that never moves (rest = 0)
      models[k] = &job.models[job.order[0]];
      pack(b, k, job.initial[job.order[0]]);
    }
  }
  LaneParams<T> p = load_params<T>(models);
  AccumulatorObserver<T> obs{job.acc, lane_run};
  alignas(64) S bx[W], by[W], bb[W], bw[W], clr[W];
  alignas(64) S px[W], att[W];
  auto put = [](const T& v, S* a) {
    if constexpr (W == 1) a[0] = v;
    else v.store_aligned(a);
  };
  // Feeds the accumulators of the lanes that reached a sample time (each at its own time).
  auto sample = [&](const double* t, const bool* which) {
    const Body<T>& s = b.lanes.body;
    const T c = std::visit([&](const auto& ter) { return clearance(p, N, ter, s); }, cfg.terrain);
    put(s.x, bx); put(s.y, by); put(s.beta, bb); put(s.W, bw); put(c, clr);
    bool angles = false;
    for (std::size_t k = 0; k < W; ++k)
      angles = angles || (which[k] && t[k] >= cfg.windows.metric_from - 1e-9 && t[k] <= cfg.windows.metric_to + 1e-9);
    if (angles) {  // foot angles feed only the order parameter, over the metric window
      T cbeta, sbeta;
      sincos(s.beta, sbeta, cbeta);
      for (int n = 0; n < N; ++n) {
        const T dn = foot_offset(n, N, p);
        // theta_n = atan2(-v.x, v.y), for all lanes at once
        put(podia::atan2(b.gx[n] - (s.x + dn * cbeta), (s.y + dn * sbeta) - b.gy[n]), px);
        put(b.att[n], att);
        for (std::size_t k = 0; k < W; ++k) {
          const int run = lane_run[k];
          if (!which[k] || run < 0) continue;
          job.theta[k * std::size_t(N) + std::size_t(n)] =
              att[k] > S(0.5) ? double(px[k]) : job.models[run].direction * job.models[run].dtheta;
        }
      }
    }
    for (std::size_t k = 0; k < W; ++k) {
      const int run = lane_run[k];
      if (!which[k] || run < 0) continue;
      job.acc[run].sample(t[k], double(bx[k]), double(by[k]), double(bb[k]), double(bw[k]),
                          std::span<const double>(job.theta + k * std::size_t(N), std::size_t(N)), double(clr[k]));
    }
  };
  // A lane's run is over: keep its failure, then refill the lane.
  auto finish = [&](std::size_t k) {
    const int run = lane_run[k];
    job.fail[run] = double(lane::get(b.lanes.fail, k));
    job.fail_time[run] = double(lane::get(b.lanes.fail_time, k));
    if (!fill(k)) return false;
    p = load_params<T>(models);
    return true;
  };
  // every run's first sample, at t = 0
  {
    double t0[W];
    bool first[W];
    for (std::size_t k = 0; k < W; ++k) {
      t0[k] = 0.0;
      first[k] = sched.active[k];
    }
    sample(t0, first);
  }
  std::visit([&](const auto& ter) { run_lanes(p, b, ter, cfg.step, clock, sched, obs, sample, [&](std::size_t k) {
               const bool again = finish(k);
               if (again) {  // the new run's first sample
                 double t0[W] = {};
                 bool only[W] = {};
                 only[k] = true;
                 sample(t0, only);
               }
               return again;
             }); },
             cfg.terrain);
}

}  // namespace podia::detail

/// Defines the chunk functions of one instruction set.
#define PODIA_DEFINE_CHUNKS(NAME, ARCH)                                                                   \
  namespace podia::detail {                                                                              \
  void NAME##_f64(const ChunkJob& job) { run_chunk<xsimd::batch<double, ARCH>>(job); }                   \
  void NAME##_f32(const ChunkJob& job) { run_chunk<xsimd::batch<float, ARCH>>(job); }                    \
  }
