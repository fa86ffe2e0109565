#pragma once
/// One instance integrated to t_end by one GPU thread (T = double), reducing its measures as it
/// goes: the body of the CUDA kernel (device.cu), and, compiled as host code, of the emulator
/// the CPU-only tests run. The physics is kernels/ itself (STYLE.md §1); this file is only the
/// loop around `podia::step`, the W = 1 case of ensemble/driver.hpp's run_batch, and the sample
/// of ensemble/chunk_impl.hpp's run_chunk:
///
///   prime events; for each tick k of dt / 2^j:  step to (k + 1) dt / 2^j; sample every
///   sample_dt (clearance, body, foot angles inside the metric window); stop once failed.
///
/// A sample of a frozen (failed) instance after its failure time is dropped, as on the CPU.
#include <cmath>

#include "cuda/job.hpp"
#include "cuda/reducer.hpp"
#include "kernels/control.hpp"
#include "kernels/events.hpp"
#include "kernels/stepper.hpp"
#include "kernels/trig.hpp"

namespace podia::cuda {

/// The foot view of instance i: foot f of array k at array(k)[f * n + i].
PODIA_HD inline Strided<double> column(const DeviceJob& job, int k, int i) {
  return {job.array(k) + i, std::ptrdiff_t(job.n)};
}

template <class Ter>
PODIA_HD inline void run_instance(const DeviceJob& job, const Ter& terrain, int i) {
  const int N = job.feet;
  const InstanceConst ic = job.consts[i];
  const LaneParams<double>& p = ic.p;
  const Feet<double> f{column(job, 0, i), column(job, 1, i), column(job, 2, i),
                       column(job, 3, i), column(job, 4, i), column(job, 5, i),
                       column(job, 16, i), column(job, 17, i)};
  const EventScratch<double> ev{column(job, 6, i),  column(job, 7, i),  column(job, 8, i),  column(job, 9, i),
                                column(job, 10, i), column(job, 11, i), column(job, 12, i), column(job, 13, i)};
  const Strided<double> attach_t = column(job, 14, i);
  const Strided<double> spectrum_y{job.spectrum_y + i, std::ptrdiff_t(job.n)};
  double local_theta[local_feet];
  const Strided<double> theta = N <= local_feet ? Strided<double>{local_theta, 1} : column(job, 15, i);
  for (int n = 0; n < N; ++n) attach_t[n] = nan_value();

  Lanes<double> lanes = job.lanes[i];
  RunReduction r;
  reset(r);
  ReduceObserver obs{&r, attach_t, job.reduce.stroke_from, job.reduce.stroke_to};
  const ReduceConfig& w = job.reduce;

  auto on_sample = [&](double t) {
    const Body<double>& s = lanes.body;
    const double c = clearance(p, N, terrain, s);
    if (lanes.alive < 0.5 && lanes.fail_time < t) return;  // frozen: its record ends
    if (inside(t, w.metric_from, w.metric_to)) {
      double cbeta, sbeta;
      sincos(s.beta, sbeta, cbeta);
      for (int n = 0; n < N; ++n) {
        const double dn = foot_offset(n, N, p);
        const double px = s.x + dn * cbeta, py = s.y + dn * sbeta;
        theta[n] = f.att[n] > 0.5 ? podia::atan2(f.gx[n] - px, py - f.gy[n]) : ic.swing_theta;
      }
    }
    sample(r, w, t, s.x, s.y, s.beta, s.W, theta, N, c, spectrum_y);
    if (r.traj_n < job.traj_cap) {
      double* out = job.traj + std::ptrdiff_t(r.traj_n) * 4 * job.n + i;
      out[0] = s.x;
      out[job.n] = s.y;
      out[2 * std::ptrdiff_t(job.n)] = s.beta;
      out[3 * std::ptrdiff_t(job.n)] = s.W;
      ++r.traj_n;
    }
  };

  on_sample(0.0);
  prime_events(p, N, f, terrain, lanes, ev);
  const std::int64_t ticks_per_step = std::int64_t(1) << ic.refine;
  const std::int64_t ticks = job.steps * ticks_per_step;
  const std::int64_t sample_ticks = job.sample_every * ticks_per_step;
  const double h = ic.h;  // = dt / 2^j, exactly ldexp(dt, -j)
  for (std::int64_t k = 0; k < ticks; ++k) {
    const double t_next = double(k + 1) * h;
    step(p, N, f, terrain, job.step, lanes, ev, h, t_next, obs);
    if ((k + 1) % sample_ticks == 0) on_sample(t_next);
    if (!(lanes.alive > 0.5)) break;  // failed: nothing left to do
  }
  r.fail = lanes.fail;
  r.fail_time = lanes.fail_time;
  job.lanes[i] = lanes;
  job.red[i] = r;
}

}  // namespace podia::cuda
