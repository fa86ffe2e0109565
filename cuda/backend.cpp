// The host side of the CUDA backend: runs -> blocks -> one GPU thread a run (see backend.hpp).
//
// A block is as many runs as the device memory holds (up to max_block_runs). Its runs are
// built by `make` on host threads, ordered by stiffness refinement (a warp's threads then
// usually share a step count), packed into the SoA arrays of a DeviceJob, integrated on the
// device (or by the host emulator), and finished on host threads: the spectrum's FFT and the
// failure / gait rule (cuda/finish.cpp).
#include "cuda/backend.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <variant>

#include "cuda/device.hpp"
#include "cuda/finish.hpp"
#include "cuda/job.hpp"
#include "cuda/thread_run.hpp"

namespace podia::cuda {
namespace {

/// Most runs in one block: bounds host memory for the RunInputs and the spectrum copies.
constexpr std::int64_t max_block_runs = std::int64_t(1) << 19;

BlockTiming g_last_timing;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TerrainDesc terrain_desc(const Terrain& t) {
  TerrainDesc d;
  if (std::holds_alternative<ProfileTerrain>(t))  // make_backend never sends one here
    throw std::invalid_argument("CUDA backend: a profile terrain's table does not reach the device");
  d.kind = int(t.index());
  if (const auto* w = std::get_if<WavyTerrain>(&t)) d.wavy = *w;
  if (const auto* s = std::get_if<StairsTerrain>(&t)) d.stairs = *s;
  return d;
}

/// Host and device bytes one run of a block takes.
std::size_t bytes_per_run(const EngineConfig& cfg, const analysis::ReduceConfig& rc, int traj_cap) {
  return sizeof(InstanceConst) + sizeof(Lanes<double>) + sizeof(analysis::RunTotals) + sizeof(int) +
         sizeof(double) * (std::size_t(feet_arrays) * std::size_t(cfg.feet) + std::size_t(rc.spectrum_cap) +
                           4 * std::size_t(traj_cap));
}

/// Everything a block owns on the host.
struct Block {
  std::vector<InstanceConst> consts;
  std::vector<Lanes<double>> lanes;
  std::vector<double> feet;
  std::vector<analysis::RunTotals> red;
  std::vector<int> traj_n;
  std::vector<double> spectrum_y, traj;
  std::vector<int> order;  ///< slot -> index in the block's runs
  DeviceJob job;
};

/// The fixed part of a job: clock, step settings, windows.
DeviceJob job_template(const EngineConfig& cfg) {
  DeviceJob j;
  j.feet = cfg.feet;
  j.step = cfg.step;
  j.clock = engine_clock(cfg);
  j.reduce = analysis::reduce_config(cfg.windows, cfg.rule);
  return j;
}

void check_input(const EngineConfig& cfg, const RunInput& in) {
  if (in.model.feet != cfg.feet || int(in.initial.gx.size()) != cfg.feet)
    throw std::invalid_argument("CUDA backend: a run's foot count differs from the ensemble's");
  if (in.model.direction != 1.0 && in.model.direction != -1.0)
    throw std::invalid_argument("CUDA backend: direction must be +1 or -1");
  if (in.engine != nullptr && in.engine != &cfg)
    throw std::invalid_argument(
        "CUDA backend: a run carries its own engine group (a sweep over dt, t_end, terrain, measure or rule "
        "keys); the GPU integrates one group: use --backend cpu");
}

/// Packs runs (already made) into a block, ordered by refinement.
void pack_block(const EngineConfig& cfg, const std::vector<RunInput>& runs, int traj_cap, Block& b) {
  const int n = int(runs.size());
  const int N = cfg.feet;
  b.job = job_template(cfg);
  b.job.n = n;
  b.job.traj_cap = traj_cap;
  b.order.resize(std::size_t(n));
  std::iota(b.order.begin(), b.order.end(), 0);
  std::stable_sort(b.order.begin(), b.order.end(),
                   [&](int a, int c) { return runs[a].refine < runs[c].refine; });
  b.consts.resize(std::size_t(n));
  b.lanes.resize(std::size_t(n));
  b.red.resize(std::size_t(n));
  b.traj_n.assign(std::size_t(n), 0);
  b.feet.assign(std::size_t(feet_arrays) * std::size_t(N) * std::size_t(n), 0.0);
  b.spectrum_y.assign(std::size_t(b.job.reduce.spectrum_cap) * std::size_t(n), 0.0);
  b.traj.assign(std::size_t(traj_cap) * 4 * std::size_t(n), 0.0);
  b.job.consts = b.consts.data();
  b.job.lanes = b.lanes.data();
  b.job.feet_data = b.feet.data();
  b.job.red = b.red.data();
  b.job.traj_n = b.traj_n.data();
  b.job.spectrum_y = b.spectrum_y.data();
  b.job.traj = b.traj.data();
  const DeviceJob& job = b.job;
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), [&](const tbb::blocked_range<int>& r) {
    for (int s = r.begin(); s != r.end(); ++s) {
      const RunInput& in = runs[std::size_t(b.order[std::size_t(s)])];
      const Model* mp = &in.model;
      InstanceConst& c = b.consts[std::size_t(s)];
      c.p = load_params<double>(&mp);  // the CPU's own constants, bit for bit
      c.refine = in.refine;
      c.swing_theta = in.model.direction * in.model.dtheta;
      pack(b.lanes[std::size_t(s)], feet_of(job, s), N, 0, in.initial);
    }
  });
}

/// Runs every thread of the block on the chosen executor.
void execute(Executor ex, const EngineConfig& cfg, Block& b, BlockTiming& timing) {
  if (ex == Executor::device) {
    const device::Timing t = device::run(b.job, terrain_desc(cfg.terrain));
    timing.upload = t.upload;
    timing.kernel = t.kernel;
    timing.download = t.download;
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const DeviceJob& job = b.job;
  std::visit(
      [&](const auto& ter) {
        tbb::parallel_for(tbb::blocked_range<int>(0, job.n, 16), [&](const tbb::blocked_range<int>& r) {
          for (int i = r.begin(); i != r.end(); ++i) run_instance(job, ter, i);
        });
      },
      cfg.terrain);
  timing.kernel = seconds_since(t0);
}

/// The block's measures, in the order of its runs.
void finish_block(const EngineConfig& cfg, const std::vector<RunInput>& runs, const Block& b,
                  analysis::RunMeasures* out) {
  const int n = b.job.n;
  const int cap = b.job.reduce.spectrum_cap;
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& r) {
    std::vector<double> y;
    y.reserve(std::size_t(cap));
    for (int s = r.begin(); s != r.end(); ++s) {
      const analysis::RunTotals& red = b.red[std::size_t(s)];
      const Lanes<double>& L = b.lanes[std::size_t(s)];
      const int ns = std::min(red.spec_n, cap);
      y.resize(std::size_t(ns));
      for (int k = 0; k < ns; ++k)
        y[std::size_t(k)] = b.spectrum_y[std::size_t(k) * std::size_t(n) + std::size_t(s)];
      const int run = b.order[std::size_t(s)];
      out[run] =
          finish(red, y, L.fail, L.fail_time, runs[std::size_t(run)].model.direction, cfg.windows, cfg.rule);
    }
  });
}

void require_device() {
  std::string why;
  if (!device::available(&why)) throw std::runtime_error("CUDA backend: " + why);
}

}  // namespace

bool cuda_available(std::string* why) { return device::available(why); }

std::string device_description() { return device::describe(); }

BlockTiming last_block_timing() { return g_last_timing; }

void run_ensemble_on(Executor ex, const EngineConfig& cfg, std::int64_t first, std::int64_t count,
                     const std::function<RunInput(std::int64_t)>& make,
                     const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done,
                     std::int64_t max_block) {
  if (count <= 0) return;
  if (ex == Executor::device) require_device();
  const analysis::ReduceConfig rc = analysis::reduce_config(cfg.windows, cfg.rule);
  std::int64_t block = max_block > 0 ? max_block : max_block_runs;
  if (ex == Executor::device) {
    // Leave a third of the free memory (and the runtime's own) alone.
    const std::size_t fit = device::free_memory() / 3 * 2 / bytes_per_run(cfg, rc, 0);
    block = std::min<std::int64_t>(block, std::max<std::int64_t>(1, std::int64_t(fit)));
  } else if (max_block <= 0) {
    block = 4096;
  }
  std::vector<RunInput> runs;
  std::vector<analysis::RunMeasures> results;
  Block b;
  for (std::int64_t b0 = first; b0 < first + count; b0 += block) {
    const int bn = int(std::min(block, first + count - b0));
    BlockTiming timing;
    timing.runs = bn;
    auto t0 = std::chrono::steady_clock::now();
    runs.assign(std::size_t(bn), RunInput{});
    tbb::parallel_for(tbb::blocked_range<int>(0, bn, 64), [&](const tbb::blocked_range<int>& r) {
      for (int k = r.begin(); k != r.end(); ++k) {
        runs[std::size_t(k)] = make(b0 + k);
        check_input(cfg, runs[std::size_t(k)]);
      }
    });
    pack_block(cfg, runs, 0, b);
    timing.host_prepare = seconds_since(t0);
    execute(ex, cfg, b, timing);
    t0 = std::chrono::steady_clock::now();
    results.assign(std::size_t(bn), analysis::RunMeasures{});
    finish_block(cfg, runs, b, results.data());
    timing.host_finish = seconds_since(t0);
    g_last_timing = timing;
    done(b0, results);
  }
}

void run_ensemble_cuda(
    const EngineConfig& cfg, std::int64_t first, std::int64_t count,
    const std::function<RunInput(std::int64_t)>& make,
    const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done) {
  run_ensemble_on(Executor::device, cfg, first, count, make, done, 0);
}

Trajectories simulate_cuda(const EngineConfig& cfg, std::span<const RunInput> runs_in, Executor ex) {
  if (ex == Executor::device) require_device();
  std::vector<RunInput> runs(runs_in.begin(), runs_in.end());
  for (const RunInput& in : runs) check_input(cfg, in);
  const DeviceJob tmpl = job_template(cfg);
  const int cap =
      int(tmpl.clock.sample_every > 0 ? tmpl.clock.steps / tmpl.clock.sample_every : tmpl.clock.samples) + 1;
  Block b;
  pack_block(cfg, runs, cap, b);
  BlockTiming timing;
  execute(ex, cfg, b, timing);
  const int n = int(runs.size());
  Trajectories out;
  out.capacity = cap;
  out.samples.assign(std::size_t(n), 0);
  for (auto* v : {&out.x, &out.y, &out.beta, &out.W})
    v->assign(std::size_t(n) * std::size_t(cap), std::nan(""));
  out.final.resize(std::size_t(n));
  out.measures.resize(std::size_t(n));
  finish_block(cfg, runs, b, out.measures.data());
  for (int s = 0; s < n; ++s) {
    const int run = b.order[std::size_t(s)];
    const int ns = b.traj_n[std::size_t(s)];
    out.samples[std::size_t(run)] = ns;
    std::vector<double>* dst[4] = {&out.x, &out.y, &out.beta, &out.W};
    for (int k = 0; k < ns; ++k)
      for (int c = 0; c < 4; ++c)
        (*dst[c])[std::size_t(run) * std::size_t(cap) + std::size_t(k)] =
            b.traj[(std::size_t(k) * 4 + std::size_t(c)) * std::size_t(n) + std::size_t(s)];
    unpack(b.lanes[std::size_t(s)], feet_of(b.job, s), cfg.feet, 0, out.final[std::size_t(run)]);
  }
  return out;
}

}  // namespace podia::cuda
