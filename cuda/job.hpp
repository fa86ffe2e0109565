#pragma once
/// The work of one block of instances for the GPU path, as plain arrays (no CUDA types, no
/// analysis headers): shared by the kernel translation unit (device.cu), the host driver
/// (backend.cpp) and the host emulator that tests the device math on CPU-only machines.
///
/// One thread integrates one instance i of n. Foot arrays are (feet x n), instance fastest,
/// so a thread reaches foot f of its instance at base[f * n + i] (a kernels::Strided view with
/// stride n) and a warp's loads of one foot are coalesced.
///
///   consts      (n)              per-instance constants (LaneParams<double>, step length, ...)
///   lanes       (n)              Lanes<double>: initial state in, final state out
///   feet        (feet_arrays x feet x n)  gx gy mode att ready fmax | gA gB gC dA dB fracA fracB fracC
///                                | attach_t | theta (order-parameter scratch for feet > 64)
///                                | amp akp (foot_amplitudes: derived, set by prime_events)
///   red         (n)              RunReduction out
///   spectrum_y  (spectrum_cap x n)   y samples inside the spectrum window (sample s at [s n + i])
///   traj        (traj_cap x 4 x n) optional: x, y, beta, W of every recorded sample
#include <cstddef>
#include <cstdint>

#include "kernels/params.hpp"
#include "kernels/state.hpp"
#include "kernels/stepper.hpp"
#include "kernels/terrain.hpp"

namespace podia::cuda {

/// Constants of one instance beyond its LaneParams.
struct InstanceConst {
  LaneParams<double> p;
  double h = 0;            ///< its step length dt / 2^refine
  double swing_theta = 0;  ///< e Delta_theta: the angle reported for a detached foot
  int refine = 0;          ///< stiffness refinement j
};

/// Windows and thresholds the reducer needs (analysis::Windows / Rule, flattened).
struct ReduceConfig {
  double metric_from = 80, metric_to = 100;
  double spectrum_from = 50, spectrum_to = 100;
  double stroke_from = 50, stroke_to = 100;
  double order_eps = 0.0628318530717958648;
  double beta_max = 0.5;  ///< rule.beta_max (the sample backstop of clause d)
  int spectrum_cap = 0;   ///< room for y samples per instance
};

/// Which terrain a block runs on (a batch shares it; std::variant does not reach the device).
struct TerrainDesc {
  int kind = 0;  ///< 0 flat, 1 wavy, 2 stairs (the index in podia::Terrain)
  FlatTerrain flat;
  WavyTerrain wavy;
  StairsTerrain stairs;
};

/// Number of (feet x n) arrays in DeviceJob::feet.
inline constexpr int feet_arrays = 18;
/// Order-parameter angles sort in a thread-local array up to this many feet.
inline constexpr int local_feet = 64;

/// What the reducer keeps per run (mirrors analysis::RunAccumulator's state; see reducer.hpp).
struct RunReduction {
  double last_t, max_abs_beta, min_clearance, nonfinite_time, touch_time, tilt_time;
  double m_t0, m_x0, m_W0, m_t1, m_x1, m_W1;  ///< first / last sample in the metric window
  double y_sum, p_sum;
  double spec_t0, spec_t1;
  double stroke_sum;
  double fail, fail_time;  ///< the integrator's FailBits and time
  int steps, metric_n, p_n, spec_n, strokes, traj_n;
};

struct DeviceJob {
  int n = 0;     ///< instances in this block
  int feet = 0;  ///< N
  StepConfig step;
  std::int64_t steps = 0;         ///< t_end / dt (base steps)
  std::int64_t sample_every = 1;  ///< sample_dt / dt
  ReduceConfig reduce;
  int traj_cap = 0;  ///< samples recorded per instance in traj (0: none)

  const InstanceConst* consts = nullptr;
  Lanes<double>* lanes = nullptr;
  double* feet_data = nullptr;
  RunReduction* red = nullptr;
  double* spectrum_y = nullptr;
  double* traj = nullptr;

  /// The start of array k of the foot data.
  PODIA_HD double* array(int k) const { return feet_data + std::ptrdiff_t(k) * feet * n; }
};

}  // namespace podia::cuda
