// The CUDA runtime side (cuda/device.hpp) of a build without a CUDA compiler: no device is
// ever available, and the host emulator (Executor::host) is the backend's only executor.
#include <stdexcept>

#include "cuda/device.hpp"

namespace podia::cuda::device {

namespace {
constexpr const char* kWhy = "built without a CUDA compiler (configure where nvcc is installed for the GPU)";
}

bool available(std::string* why) {
  if (why) *why = kWhy;
  return false;
}

std::string describe() { return kWhy; }

std::size_t free_memory() { return 0; }

Timing run(const DeviceJob&, const TerrainDesc&) {
  throw std::runtime_error(std::string("CUDA backend: ") + kWhy);
}

}  // namespace podia::cuda::device
