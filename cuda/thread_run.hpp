#pragma once
/// One instance integrated to t_end by one GPU thread (T = double), reducing its measures as it
/// goes: the body of the CUDA kernel (device.cu), and, compiled as host code, of the emulator
/// the CPU-only tests run. Nothing here is the GPU's own: the physics is kernels/ (docs/design.md,
/// rule 1), the loop is ensemble/driver.hpp's run_lanes with W = 1, the samples and events are
/// ensemble/sampler.hpp's and the reducer is analysis/run_totals.hpp, as on the CPU. This
/// file only points them at the thread's columns of the block (cuda/job.hpp).
#include "analysis/run_totals.hpp"
#include "cuda/job.hpp"
#include "ensemble/driver.hpp"
#include "ensemble/sampler.hpp"
#include "kernels/events.hpp"
#include "kernels/stepper.hpp"

namespace podia::cuda {

template <class Ter>
PODIA_HD inline void run_instance(const DeviceJob& job, const Ter& terrain, int i) {
  const int N = job.feet;
  const InstanceConst ic = job.consts[i];
  LaneParams<double> p = ic.p;
  const Feet<double> f = feet_of(job, i);
  const EventScratch<double> ev = scratch_of(job, i);
  const Strided<double> attach_t = column(job, col_attach_t, i);
  const Strided<double> spectrum_y{job.spectrum_y + i, std::ptrdiff_t(job.n)};
  double local_theta[local_feet];
  const Strided<double> theta = N <= local_feet ? Strided<double>{local_theta, 1} : column(job, col_theta, i);
  for (int n = 0; n < N; ++n) attach_t[n] = analysis::nan_value();

  Lanes<double> lanes = job.lanes[i];
  const analysis::ReduceConfig& w = job.reduce;
  analysis::RunTotals r;
  analysis::reset(r);
  int traj_n = 0;
  auto forward = [&](std::size_t, double t, int foot, EventKind kind) {
    analysis::reduce_event(r, w, attach_t, t, foot, kind);
  };
  LaneEvents<double, decltype(forward)> obs{forward};
  auto sample = [&](const double* t, const bool* which) {
    sample_lanes(p, N, terrain, lanes, f, w.metric_from, w.metric_to, t, which, &ic.swing_theta, &theta,
                 [&](std::size_t, double tk, double x, double y, double beta, double Wk,
                     Strided<const double> th, double clr, double push, double pull, double pulling) {
                   // the angles sort where they lie
                   analysis::reduce_sample(r, w, tk, x, y, beta, Wk, th, theta, N, clr, spectrum_y, push,
                                           pull, pulling);
                   if (traj_n < job.traj_cap) {
                     double* out = job.traj + std::ptrdiff_t(traj_n) * 4 * job.n + i;
                     out[0] = x;
                     out[job.n] = y;
                     out[2 * std::ptrdiff_t(job.n)] = beta;
                     out[3 * std::ptrdiff_t(job.n)] = Wk;
                     ++traj_n;
                   }
                 });
  };
  {  // the first sample, at t = 0
    const double t0 = 0.0;
    const bool first = true;
    sample(&t0, &first);
  }
  LaneSchedule<1> sched;
  sched.active[0] = true;
  sched.refine[0] = ic.refine;
  run_lanes(p, lanes, N, f, ev, terrain, job.step, job.clock, sched, obs, sample,
            [](std::size_t) { return false; });
  job.lanes[i] = lanes;
  job.red[i] = r;
  job.traj_n[i] = traj_n;
}

}  // namespace podia::cuda
