#pragma once
/// The CUDA runtime side of the backend (device.cu), behind a plain C++ interface.
#include <cstddef>
#include <string>

#include "cuda/job.hpp"

namespace podia::cuda::device {

/// Whether a device is usable; otherwise the reason in `why`.
bool available(std::string* why);
/// Name, SM count and memory of device 0.
std::string describe();
/// Free device memory in bytes (0 when there is no device).
std::size_t free_memory();

/// Seconds spent in each phase of `run`.
struct Timing {
  double upload = 0, kernel = 0, download = 0;
};

/// Copies the job's host arrays to the device, integrates every instance on terrain `ter`
/// and copies back lanes, red, spectrum_y and traj (the job's pointers are host memory).
/// Throws std::runtime_error with the CUDA error on failure.
Timing run(const DeviceJob& host_job, const TerrainDesc& ter);

}  // namespace podia::cuda::device
