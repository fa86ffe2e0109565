#pragma once
/// podia's CUDA backend: the ensemble engine's contract (ensemble/engine.hpp) on one GPU.
///
/// One thread integrates one run in double precision with the kernels/ physics, its state kept
/// on the GPU for the whole integration (SoA, instance fastest) and its measures reduced in the
/// thread; only per-run reductions (and the spectrum window's y samples, whose FFT is the
/// host's analysis::vertical_spectrum) come back. Results equal the CPU engine's: a thread runs
/// the CPU engine's own driver (ensemble/driver.hpp, one lane), sampler (ensemble/sampler.hpp)
/// and reducer (analysis/run_totals.hpp), device code is compiled without fused multiply-add,
/// and the foot angles use podia::atan2 (kernels/trig.hpp): device and host agree bit for bit
/// by construction. Without nvcc only the host emulator is built (Executor::host).
///
/// Plain C++: no CUDA type appears here, so any target may include it.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "analysis/run_measures.hpp"
#include "ensemble/engine.hpp"

namespace podia::cuda {

/// True when a CUDA device can run the backend; otherwise false with the reason in `why`
/// (one line, e.g. "no CUDA driver (cudaErrorInsufficientDriver)").
bool cuda_available(std::string* why = nullptr);

/// One line naming the device (name, SMs, memory), or the reason there is none.
std::string device_description();

/// Integrates runs [first, first + count) on the GPU with the contract of podia::run_ensemble:
/// `make(run)` builds each run's input (called from several host threads), `done` receives
/// blocks of consecutive finished runs in run order. Throws std::runtime_error (one line)
/// when no usable GPU is present.
void run_ensemble_cuda(const EngineConfig& cfg, std::int64_t first, std::int64_t count,
                       const std::function<RunInput(std::int64_t)>& make,
                       const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done);

/// Where the block's threads run: the GPU, or the host emulator (the same thread code compiled
/// for the CPU, one host thread per run; for tests on machines without a GPU).
enum class Executor { device, host };

/// Per-run samples x, y, beta, W every sample_dt from t = 0, as the GPU integrated them.
struct Trajectories {
  int capacity = 0;                             ///< samples per run
  std::vector<int> samples;                     ///< (runs) samples recorded (a failed run's record ends)
  std::vector<double> x, y, beta, W;            ///< (runs x capacity), run-major
  std::vector<Instance> final;                  ///< (runs) state at the end
  std::vector<analysis::RunMeasures> measures;  ///< (runs)
};

/// Integrates `runs` as one block and keeps their sampled trajectories (tests, debugging).
Trajectories simulate_cuda(const EngineConfig& cfg, std::span<const RunInput> runs,
                           Executor ex = Executor::device);

/// run_ensemble_cuda with a chosen executor (Executor::host works without a GPU).
/// `max_block`: most runs integrated at once (0: as many as the device memory allows).
void run_ensemble_on(Executor ex, const EngineConfig& cfg, std::int64_t first, std::int64_t count,
                     const std::function<RunInput(std::int64_t)>& make,
                     const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done,
                     std::int64_t max_block = 0);

/// Timing of the last block run_ensemble_on integrated on the device (seconds).
struct BlockTiming {
  double kernel = 0, upload = 0, download = 0, host_prepare = 0, host_finish = 0;
  std::int64_t runs = 0;
};
BlockTiming last_block_timing();

}  // namespace podia::cuda
