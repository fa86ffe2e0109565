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

template <class T>
void run_chunk(const ChunkJob& job) {
  using S = lane::scalar_t<T>;
  constexpr std::size_t W = lane::width<T>;
  const EngineConfig& cfg = *job.cfg;
  const int N = cfg.feet;
  const Clock clock{cfg.dt, std::llround(cfg.t_end / cfg.dt),
                    std::max<std::int64_t>(1, std::llround(cfg.windows.sample_dt / cfg.dt))};
  BatchStorage<T> b(N);
  alignas(64) S bx[W], by[W], bb[W], bw[W], clr[W], alive[W], ft[W];
  alignas(64) S px[W], py[W], gx[W], gy[W], att[W];
  for (int start = 0; start < job.runs; start += int(W)) {
    int lane_run[W];
    const Model* models[W];
    int refine[W];
    for (std::size_t k = 0; k < W; ++k) {
      const int slot = start + int(k);
      const int run = job.order[slot < job.runs ? slot : job.runs - 1];
      lane_run[k] = slot < job.runs ? run : -1;
      models[k] = &job.models[run];
      refine[k] = job.refine[run];
      pack(b, k, job.initial[run]);
    }
    const LaneParams<T> p = load_params<T>(models);
    AccumulatorObserver<T> obs{job.acc, lane_run};
    auto sample = [&](double t) {
      const Body<T>& s = b.lanes.body;
      const T c = std::visit([&](const auto& ter) { return clearance(p, N, ter, s); }, cfg.terrain);
      if constexpr (W == 1) {
        bx[0] = s.x; by[0] = s.y; bb[0] = s.beta; bw[0] = s.W; clr[0] = c; alive[0] = b.lanes.alive;
        ft[0] = b.lanes.fail_time;
      } else {
        s.x.store_aligned(bx); s.y.store_aligned(by); s.beta.store_aligned(bb); s.W.store_aligned(bw);
        c.store_aligned(clr); b.lanes.alive.store_aligned(alive); b.lanes.fail_time.store_aligned(ft);
      }
      const bool angles = t >= cfg.windows.metric_from - 1e-9 && t <= cfg.windows.metric_to + 1e-9;
      T cbeta, sbeta;
      sincos(s.beta, sbeta, cbeta);
      for (int n = 0; angles && n < N; ++n) {
        const T dn = foot_offset(n, N, p);
        const T pxn = s.x + dn * cbeta, pyn = s.y + dn * sbeta;
        if constexpr (W == 1) {
          px[0] = pxn; py[0] = pyn; gx[0] = b.gx[n]; gy[0] = b.gy[n]; att[0] = b.att[n];
        } else {
          pxn.store_aligned(px); pyn.store_aligned(py); b.gx[n].store_aligned(gx); b.gy[n].store_aligned(gy);
          b.att[n].store_aligned(att);
        }
        for (std::size_t k = 0; k < W; ++k) {
          const int run = lane_run[k];
          if (run < 0) continue;
          job.theta[k * std::size_t(N) + std::size_t(n)] =
              att[k] > S(0.5) ? std::atan2(double(gx[k]) - double(px[k]), double(py[k]) - double(gy[k]))
                              : job.models[run].direction * job.models[run].dtheta;
        }
      }
      for (std::size_t k = 0; k < W; ++k) {
        const int run = lane_run[k];
        if (run < 0 || (alive[k] < S(0.5) && double(ft[k]) < t)) continue;  // frozen: its record ends
        job.acc[run].sample(t, double(bx[k]), double(by[k]), double(bb[k]), double(bw[k]),
                            std::span<const double>(job.theta + k * std::size_t(N), std::size_t(N)),
                            double(clr[k]));
      }
    };
    sample(0.0);
    std::visit([&](const auto& ter) { run_batch(p, b, ter, cfg.step, clock, refine, obs, sample); }, cfg.terrain);
    alignas(64) S fb[W], fts[W];
    if constexpr (W == 1) {
      fb[0] = b.lanes.fail;
      fts[0] = b.lanes.fail_time;
    } else {
      b.lanes.fail.store_aligned(fb);
      b.lanes.fail_time.store_aligned(fts);
    }
    for (std::size_t k = 0; k < W; ++k) {
      if (lane_run[k] < 0) continue;
      job.fail[lane_run[k]] = double(fb[k]);
      job.fail_time[lane_run[k]] = double(fts[k]);
    }
  }
}

}  // namespace podia::detail

/// Defines the chunk functions of one instruction set.
#define PODIA_DEFINE_CHUNKS(NAME, ARCH)                                                                   \
  namespace podia::detail {                                                                              \
  void NAME##_f64(const ChunkJob& job) { run_chunk<xsimd::batch<double, ARCH>>(job); }                   \
  void NAME##_f32(const ChunkJob& job) { run_chunk<xsimd::batch<float, ARCH>>(job); }                    \
  }
