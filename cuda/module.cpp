// libpodia_cuda.so's one exported symbol: the CUDA backend's functions, for a caller built
// with the same layouts (backend/module.hpp's abi_tag).
#include "backend/module.hpp"

#include "cuda/backend.hpp"
#include "cuda/module_api.hpp"

extern "C" __attribute__((visibility("default"))) const void* podia_cuda_entry(const char* abi) {
  static const podia::cuda::ModuleApi api{
      [](std::string* why) { return podia::cuda::cuda_available(why); },
      [] { return podia::cuda::device_description(); },
      [](const podia::EngineConfig& cfg, std::int64_t first, std::int64_t count,
         const std::function<podia::RunInput(std::int64_t)>& make,
         const std::function<void(std::int64_t, std::span<const podia::analysis::RunMeasures>)>& done) {
        podia::cuda::run_ensemble_cuda(cfg, first, count, make, done);
      }};
  if (!abi || podia::module::abi_tag() != abi) return nullptr;
  return &api;
}
