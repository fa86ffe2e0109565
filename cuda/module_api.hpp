#pragma once
/// The CUDA backend as a module (libpodia_cuda.so, cuda/module.cpp), opened at run time by
/// backend/backend.cpp: the command, libpodia and the Python module never link libcudart.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "analysis/run_measures.hpp"
#include "ensemble/engine.hpp"

namespace podia::cuda {

/// What the module hands out (cuda/backend.hpp's functions of the same names).
struct ModuleApi {
  bool (*cuda_available)(std::string* why);
  std::string (*device_description)();
  void (*run_ensemble_cuda)(
      const EngineConfig& cfg, std::int64_t first, std::int64_t count,
      const std::function<RunInput(std::int64_t)>& make,
      const std::function<void(std::int64_t, std::span<const analysis::RunMeasures>)>& done);
};

inline constexpr const char* kModuleFile = "libpodia_cuda.so";
inline constexpr const char* kModuleEntry = "podia_cuda_entry";

}  // namespace podia::cuda
