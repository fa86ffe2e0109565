#pragma once
/// The body of a chunk for one lane type T: included by exactly one translation unit per
/// instruction set. Only lane-vector code is instantiated here (see engine.hpp).
#include <cmath>
#include <variant>

#include "ensemble/driver.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/sampler.hpp"

namespace podia::detail {

/// Integrates a chunk's runs W lanes at a time; a lane whose run finishes or fails takes the
/// next run of the chunk at once, so short (failed) runs leave no lane idle.
template <class T>
void run_chunk(const ChunkJob& job) {
  constexpr std::size_t W = lane::width<T>;
  const EngineConfig& cfg = *job.cfg;
  const int N = cfg.feet;
  const Clock clock = engine_clock(cfg);
  BatchStorage<T> b(N);
  LaneSchedule<W> sched;
  int lane_run[W];
  double swing[W];  // e Delta_theta of each lane's run: a detached foot's angle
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
    swing[k] = job.models[run].direction * job.models[run].dtheta;
    sched.refine[k] = job.refine[run];
    pack(b, k, job.initial[run]);
    return true;
  };
  for (std::size_t k = 0; k < W; ++k) {
    sched.active[k] = fill(k);
    if (!sched.active[k]) {  // padding: a valid state that never moves (rest = 0)
      models[k] = &job.models[job.order[0]];
      swing[k] = 0;
      pack(b, k, job.initial[job.order[0]]);
    }
  }
  LaneParams<T> p = load_params<T>(models);
  auto forward = [&](std::size_t k, double t, int foot, EventKind kind) {
    if (lane_run[k] >= 0) job.acc[lane_run[k]].event(t, foot, kind);
  };
  LaneEvents<T, decltype(forward)> obs{forward};
  Strided<double> theta[W];
  for (std::size_t k = 0; k < W; ++k) theta[k] = {job.theta + k * std::size_t(N), 1};
  const Feet<T> f = b.view();
  std::visit(
      [&](const auto& ter) {
        // Feeds the accumulators of the lanes that reached a sample time (each at its own time).
        auto sample = [&](const double* t, const bool* which) {
          sample_lanes(
              p, N, ter, b.lanes, f, cfg.windows.metric_from, cfg.windows.metric_to, t, which, swing, theta,
              [&](std::size_t k, double tk, double x, double y, double beta, double Wk,
                  Strided<const double> th, double clr, double push, double pull, double pulling) {
                if (lane_run[k] < 0) return;
                job.acc[lane_run[k]].sample(tk, x, y, beta, Wk, std::span<const double>(th.p, std::size_t(N)),
                                            clr, push, pull, pulling);
              });
        };
        // A lane's run is over: keep its failure, then refill the lane (and take the new
        // run's first sample, at t = 0).
        auto finish = [&](std::size_t k) {
          const int run = lane_run[k];
          job.fail[run] = double(lane::get(b.lanes.fail, k));
          job.fail_time[run] = double(lane::get(b.lanes.fail_time, k));
          if (!fill(k)) return false;
          p = load_params<T>(models);
          double t0[W] = {};
          bool only[W] = {};
          only[k] = true;
          sample(t0, only);
          return true;
        };
        {  // every run's first sample, at t = 0
          double t0[W] = {};
          bool first[W];
          for (std::size_t k = 0; k < W; ++k) first[k] = sched.active[k];
          sample(t0, first);
        }
        run_lanes(p, b, ter, cfg.step, clock, sched, obs, sample, finish);
      },
      cfg.terrain);
}

}  // namespace podia::detail

/// Defines the chunk functions of one instruction set.
#define PODIA_DEFINE_CHUNKS(NAME, ARCH)                                                \
  namespace podia::detail {                                                            \
  void NAME##_f64(const ChunkJob& job) { run_chunk<xsimd::batch<double, ARCH>>(job); } \
  void NAME##_f32(const ChunkJob& job) { run_chunk<xsimd::batch<float, ARCH>>(job); }  \
  }
