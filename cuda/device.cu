// The CUDA kernel (a thin entry point over cuda/thread_run.hpp, which the CPU build compiles
// too) and the runtime calls around it: device query, buffers, copies, launch.
#include <cuda_runtime.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "cuda/device.hpp"
#include "cuda/thread_run.hpp"

namespace podia::cuda {
namespace {

template <class Ter>
__global__ void __launch_bounds__(128) integrate_kernel(DeviceJob job, Ter terrain) {
  const int i = int(blockIdx.x) * int(blockDim.x) + int(threadIdx.x);
  if (i < job.n) run_instance(job, terrain, i);
}

void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("CUDA: ") + what + ": " + cudaGetErrorName(e) + " (" +
                             cudaGetErrorString(e) + ")");
}

/// A device allocation freed on scope exit.
struct Buffer {
  void* p = nullptr;
  explicit Buffer(std::size_t bytes) {
    if (bytes) check(cudaMalloc(&p, bytes), "cudaMalloc");
  }
  ~Buffer() {
    if (p) cudaFree(p);
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  template <class T>
  T* as() const {
    return static_cast<T*>(p);
  }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

namespace device {

bool available(std::string* why) {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) {
    if (why)
      *why =
          std::string("no usable CUDA device: ") + cudaGetErrorName(e) + " (" + cudaGetErrorString(e) + ")";
    cudaGetLastError();  // clear the sticky error
    return false;
  }
  if (count == 0) {
    if (why) *why = "no CUDA device found";
    return false;
  }
  cudaDeviceProp prop{};
  if (cudaGetDeviceProperties(&prop, 0) != cudaSuccess || prop.major < 8) {
    if (why) *why = "CUDA device 0 is older than compute capability 8.0 (this build targets sm_80 and sm_90)";
    return false;
  }
  return true;
}

std::string describe() {
  std::string why;
  if (!available(&why)) return why;
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, 0);
  return std::string(prop.name) + ", " + std::to_string(prop.multiProcessorCount) + " SMs, sm_" +
         std::to_string(prop.major) + std::to_string(prop.minor) + ", " +
         std::to_string(prop.totalGlobalMem >> 20) + " MiB";
}

std::size_t free_memory() {
  std::size_t free_b = 0, total_b = 0;
  if (cudaMemGetInfo(&free_b, &total_b) != cudaSuccess) return 0;
  return free_b;
}

Timing run(const DeviceJob& h, const TerrainDesc& ter) {
  Timing timing;
  const std::size_t n = std::size_t(h.n);
  if (n == 0) return timing;
  const std::size_t foot_cells = std::size_t(h.feet) * n;
  const std::size_t spec_cells = std::size_t(h.reduce.spectrum_cap) * n;
  const std::size_t traj_cells = std::size_t(h.traj_cap) * 4 * n;
  auto t0 = std::chrono::steady_clock::now();
  Buffer consts(n * sizeof(InstanceConst)), lanes(n * sizeof(Lanes<double>));
  Buffer feet(std::size_t(feet_arrays) * foot_cells * sizeof(double)), red(n * sizeof(analysis::RunTotals));
  Buffer traj_n(n * sizeof(int));
  Buffer spec(spec_cells * sizeof(double)), traj(traj_cells * sizeof(double));
  check(cudaMemcpy(consts.p, h.consts, n * sizeof(InstanceConst), cudaMemcpyHostToDevice), "copy constants");
  check(cudaMemcpy(lanes.p, h.lanes, n * sizeof(Lanes<double>), cudaMemcpyHostToDevice), "copy state");
  // Only the six state arrays (gx gy mode att ready fmax) carry input; the rest is scratch.
  check(cudaMemcpy(feet.p, h.feet_data, 6 * foot_cells * sizeof(double), cudaMemcpyHostToDevice),
        "copy feet");
  timing.upload = seconds_since(t0);

  DeviceJob d = h;
  d.consts = consts.as<InstanceConst>();
  d.lanes = lanes.as<Lanes<double>>();
  d.feet_data = feet.as<double>();
  d.red = red.as<analysis::RunTotals>();
  d.traj_n = traj_n.as<int>();
  d.spectrum_y = spec.as<double>();
  d.traj = traj.as<double>();
  const int threads = 128;
  const int blocks = int((n + threads - 1) / threads);
  t0 = std::chrono::steady_clock::now();
  switch (ter.kind) {
    case 0:
      integrate_kernel<<<blocks, threads>>>(d, ter.flat);
      break;
    case 1:
      integrate_kernel<<<blocks, threads>>>(d, ter.wavy);
      break;
    default:
      integrate_kernel<<<blocks, threads>>>(d, ter.stairs);
      break;
  }
  check(cudaGetLastError(), "kernel launch");
  check(cudaDeviceSynchronize(), "kernel");
  timing.kernel = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  check(cudaMemcpy(h.lanes, lanes.p, n * sizeof(Lanes<double>), cudaMemcpyDeviceToHost), "copy state back");
  check(cudaMemcpy(h.red, red.p, n * sizeof(analysis::RunTotals), cudaMemcpyDeviceToHost),
        "copy reductions back");
  check(cudaMemcpy(h.traj_n, traj_n.p, n * sizeof(int), cudaMemcpyDeviceToHost),
        "copy trajectory counts back");
  if (spec_cells)
    check(cudaMemcpy(h.spectrum_y, spec.p, spec_cells * sizeof(double), cudaMemcpyDeviceToHost),
          "copy spectrum back");
  if (traj_cells)
    check(cudaMemcpy(h.traj, traj.p, traj_cells * sizeof(double), cudaMemcpyDeviceToHost),
          "copy trajectories back");
  // The final foot state, for tests and trajectories (small next to the spectrum).
  check(cudaMemcpy(h.feet_data, feet.p, 6 * foot_cells * sizeof(double), cudaMemcpyDeviceToHost),
        "copy feet back");
  timing.download = seconds_since(t0);
  return timing;
}

}  // namespace device
}  // namespace podia::cuda
