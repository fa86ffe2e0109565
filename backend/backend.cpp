#include "backend/backend.hpp"

#include "backend/module.hpp"
#include "config/run_config.hpp"  // ConfigError
#include "cuda/module_api.hpp"

namespace podia {
namespace {

/// TBB threads and SIMD lanes on this process, or on every rank of an MPI job.
class CpuBackend final : public Backend {
 public:
  CpuBackend(const EngineConfig& cfg, const EngineOptions& opt, const Distributed& world)
      : cfg_(cfg), opt_(opt), world_(world) {}
  void run(std::int64_t first, std::int64_t count, const Make& make, const Done& done) override {
    run_distributed(cfg_, opt_, first, count, make, done);  // run_ensemble with one rank
  }
  nlohmann::json describe() const override {
    nlohmann::json j = {{"backend", "cpu"},
                        {"isa", to_string(opt_.isa)},
                        {"lanes", lane_width(opt_.isa, opt_.precision)},
                        {"threads", opt_.threads},
                        {"chunk", opt_.chunk}};
    if (world_.size > 1) j["ranks"] = world_.size;  // MPI ranks, each with `threads` threads
    return j;
  }
  std::string summary() const override {
    return to_string(opt_.isa) + " x" + std::to_string(lane_width(opt_.isa, opt_.precision)) + " lanes, " +
           std::to_string(opt_.threads) + " threads" +
           (world_.size > 1 ? " x " + std::to_string(world_.size) + " ranks" : "");
  }

 private:
  EngineConfig cfg_;
  EngineOptions opt_;
  Distributed world_;
};

/// The CUDA backend's module (libpodia_cuda.so), opened on the first ask; nullptr with `why`
/// when it is not installed or does not open (no libcudart on this machine).
const cuda::ModuleApi* cuda_module(std::string* why) {
  std::string w;
  auto* api = static_cast<const cuda::ModuleApi*>(module::open(cuda::kModuleFile, cuda::kModuleEntry, &w));
  if (!api && why)
    *why = "the CUDA backend (" + std::string(cuda::kModuleFile) + ", package podia-cuda) " + w;
  return api;
}

class CudaBackend final : public Backend {
 public:
  CudaBackend(const cuda::ModuleApi* api, const EngineConfig& cfg, const EngineOptions& opt)
      : api_(api), cfg_(cfg), opt_(opt) {}
  void run(std::int64_t first, std::int64_t count, const Make& make, const Done& done) override {
    api_->run_ensemble_cuda(cfg_, first, count, make, done);
  }
  nlohmann::json describe() const override {
    return {{"backend", "cuda"},          {"device", api_->device_description()},
            {"isa", to_string(opt_.isa)}, {"lanes", lane_width(opt_.isa, opt_.precision)},
            {"threads", opt_.threads},    {"chunk", opt_.chunk}};
  }
  std::string summary() const override {
    return "cuda x1 lanes, " + std::to_string(opt_.threads) + " threads";
  }

 private:
  const cuda::ModuleApi* api_;
  EngineConfig cfg_;
  EngineOptions opt_;
};

}  // namespace

std::unique_ptr<Backend> make_backend(const std::string& which, const EngineConfig& cfg,
                                      const EngineOptions& opt, const Distributed& world,
                                      std::int64_t groups) {
  if (which != "cpu" && which != "cuda" && which != "auto")
    throw ConfigError("--backend '" + which + "': must be cpu, cuda or auto");
  bool use_cuda = false;
  const cuda::ModuleApi* api = nullptr;
  if (which != "cpu") {
    std::string why;
    api = cuda_module(&why);
    const bool gpu = api && api->cuda_available(&why);
    if (which == "cuda" && !gpu) throw ConfigError("--backend cuda: " + why);
    if (which == "cuda" && opt.precision != Precision::f64)
      throw ConfigError("--backend cuda: runs in double precision only (drop --precision float)");
    use_cuda = gpu && opt.precision == Precision::f64;
  }
  if (groups > 1 && use_cuda) {  // the device integrates one engine group
    if (which == "cuda")
      throw ConfigError(
          "--backend cuda: this sweep varies keys shared by a batch (dt, t_end, terrain, measure or "
          "rule keys: " +
          std::to_string(groups) + " groups); the GPU runs one group (use --backend cpu)");
    use_cuda = false;
  }
  if (use_cuda && std::holds_alternative<ProfileTerrain>(cfg.terrain)) {  // its table lives on the host
    if (which == "cuda")
      throw ConfigError(
          "--backend cuda: terrain \"profile\" or \"rough\" runs on the CPU only (use --backend cpu)");
    use_cuda = false;
  }
  if (world.size > 1 && use_cuda) {  // MPI ranks integrate on their CPUs (for now)
    if (which == "cuda") throw ConfigError("--backend cuda: not with several MPI ranks (use --backend cpu)");
    use_cuda = false;
  }
  if (use_cuda) return std::make_unique<CudaBackend>(api, cfg, opt);
  return std::make_unique<CpuBackend>(cfg, opt, world);
}

}  // namespace podia
