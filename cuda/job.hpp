#pragma once
/// The work of one block of instances for the GPU path, as plain arrays (no CUDA types, and
/// only the PODIA_HD parts of analysis/ and ensemble/): shared by the kernel translation unit
/// (device.cu), the host driver (backend.cpp) and the host emulator that tests the device math
/// on CPU-only machines.
///
/// One thread integrates one instance i of n. Foot arrays are (feet x n), instance fastest,
/// so a thread reaches foot f of its instance at base[f * n + i] (a kernels::Strided view with
/// stride n) and a warp's loads of one foot are coalesced.
///
///   consts      (n)              per-instance constants (LaneParams<double>, refinement, ...)
///   lanes       (n)              Lanes<double>: initial state in, final state out
///   feet        (feet_arrays x feet x n)  gx gy mode att ready fmax | gA gB gC dA dB fracA fracB fracC
///                                | attach_t | theta (order-parameter scratch for feet > 64)
///                                | amp akp (foot_amplitudes: derived, set by prime_events)
///                                | gKe gKp fracKe fracKp (the kink functions' scratch) | seg
///                                | gD gF fracD fracF (the grip functions' scratch)
///   red         (n)              analysis::RunTotals out (the reducer every backend runs)
///   traj_n      (n)              samples recorded in traj
///   spectrum_y  (spectrum_cap x n)   y samples inside the spectrum window (sample s at [s n + i])
///   traj        (traj_cap x 4 x n) optional: x, y, beta, W of every recorded sample
#include <cstddef>
#include <cstdint>

#include "analysis/run_totals.hpp"
#include "ensemble/driver.hpp"
#include "kernels/params.hpp"
#include "kernels/state.hpp"
#include "kernels/stepper.hpp"
#include "kernels/terrain.hpp"

namespace podia::cuda {

/// Constants of one instance beyond its LaneParams.
struct InstanceConst {
  LaneParams<double> p;
  double swing_theta = 0;  ///< e Delta_theta: the angle reported for a detached foot
  int refine = 0;          ///< stiffness refinement j: the instance steps with dt / 2^j
};

/// Which terrain a block runs on (a batch shares it; std::variant does not reach the device).
struct TerrainDesc {
  int kind = 0;  ///< 0 flat, 1 wavy, 2 stairs (the index in podia::Terrain)
  FlatTerrain flat;
  WavyTerrain wavy;
  StairsTerrain stairs;
};

/// The (feet x n) arrays of DeviceJob::feet by name, in their order there: the foot state
/// (Feet), the event scratch (EventScratch) and the device's own scratch; `feet_arrays` counts
/// them. The order is the layout, so a new array goes last.
// clang-format off
enum FootArray : int {
  col_gx, col_gy, col_mode, col_att, col_ready, col_fmax,                   // Feet: the state
  col_gA, col_gB, col_gC, col_dA, col_dB, col_fracA, col_fracB, col_fracC,  // EventScratch
  col_attach_t,                                                             // the reducer's
  col_theta,                                                                // p's sort, > 64 feet
  col_amp, col_akp,                                                         // Feet: derived
  col_gKe, col_gKp, col_fracKe, col_fracKp,                                 // EventScratch: kinks
  col_seg,                                                                  // Feet: Phi's piece
  col_gD, col_gF, col_fracD, col_fracF,                                     // EventScratch: grip
  feet_arrays
};
// clang-format on
static_assert(feet_arrays == 27, "the device's foot arrays");
/// Order-parameter angles sort in a thread-local array up to this many feet.
inline constexpr int local_feet = 64;

struct DeviceJob {
  int n = 0;     ///< instances in this block
  int feet = 0;  ///< N
  StepConfig step;
  Clock clock;  ///< base step and step counts (engine_clock)
  analysis::ReduceConfig reduce;
  int traj_cap = 0;  ///< samples recorded per instance in traj (0: none)

  const InstanceConst* consts = nullptr;
  Lanes<double>* lanes = nullptr;
  double* feet_data = nullptr;
  analysis::RunTotals* red = nullptr;  ///< (n) the reducer's totals out
  int* traj_n = nullptr;               ///< (n) samples recorded in traj
  double* spectrum_y = nullptr;
  double* traj = nullptr;

  /// The start of array k of the foot data.
  PODIA_HD double* array(int k) const { return feet_data + std::ptrdiff_t(k) * feet * n; }
};

/// The foot view of instance i: foot f of array k at array(k)[f * n + i].
PODIA_HD inline Strided<double> column(const DeviceJob& job, int k, int i) {
  return {job.array(k) + i, std::ptrdiff_t(job.n)};
}

/// Instance i's foot state.
PODIA_HD inline Feet<double> feet_of(const DeviceJob& job, int i) {
  return {column(job, col_gx, i),  column(job, col_gy, i),    column(job, col_mode, i),
          column(job, col_att, i), column(job, col_ready, i), column(job, col_fmax, i),
          column(job, col_amp, i), column(job, col_akp, i),   column(job, col_seg, i)};
}

/// Instance i's event scratch.
PODIA_HD inline EventScratch<double> scratch_of(const DeviceJob& job, int i) {
  return {column(job, col_gA, i),    column(job, col_gB, i),     column(job, col_gC, i),
          column(job, col_dA, i),    column(job, col_dB, i),     column(job, col_fracA, i),
          column(job, col_fracB, i), column(job, col_fracC, i),  column(job, col_gKe, i),
          column(job, col_gKp, i),   column(job, col_fracKe, i), column(job, col_fracKp, i),
          column(job, col_gD, i),    column(job, col_gF, i),     column(job, col_fracD, i),
          column(job, col_fracF, i)};
}

}  // namespace podia::cuda
