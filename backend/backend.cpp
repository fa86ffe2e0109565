#include "backend/backend.hpp"

#include "config/run_config.hpp"  // ConfigError
#if PODIA_HAVE_CUDA
#include "cuda/backend.hpp"
#endif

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

#if PODIA_HAVE_CUDA
class CudaBackend final : public Backend {
 public:
  CudaBackend(const EngineConfig& cfg, const EngineOptions& opt) : cfg_(cfg), opt_(opt) {}
  void run(std::int64_t first, std::int64_t count, const Make& make, const Done& done) override {
    cuda::run_ensemble_cuda(cfg_, first, count, make, done);
  }
  nlohmann::json describe() const override {
    return {{"backend", "cuda"},          {"device", cuda::device_description()},
            {"isa", to_string(opt_.isa)}, {"lanes", lane_width(opt_.isa, opt_.precision)},
            {"threads", opt_.threads},    {"chunk", opt_.chunk}};
  }
  std::string summary() const override {
    return "cuda x1 lanes, " + std::to_string(opt_.threads) + " threads";
  }

 private:
  EngineConfig cfg_;
  EngineOptions opt_;
};
#endif

}  // namespace

std::unique_ptr<Backend> make_backend(const std::string& which, const EngineConfig& cfg,
                                      const EngineOptions& opt, const Distributed& world,
                                      std::int64_t groups) {
  if (which != "cpu" && which != "cuda" && which != "auto")
    throw ConfigError("--backend '" + which + "': must be cpu, cuda or auto");
  bool use_cuda = false;
  if (which != "cpu") {
#if PODIA_HAVE_CUDA
    std::string why;
    const bool gpu = cuda::cuda_available(&why);
    if (which == "cuda" && !gpu) throw ConfigError("--backend cuda: " + why);
    if (which == "cuda" && opt.precision != Precision::f64)
      throw ConfigError("--backend cuda: runs in double precision only (drop --precision float)");
    use_cuda = gpu && opt.precision == Precision::f64;
#else
    if (which == "cuda")
      throw ConfigError(
          "--backend cuda: this podia was built without CUDA (configure with -DPODIA_WITH_CUDA=ON where nvcc "
          "is installed)");
#endif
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
#if PODIA_HAVE_CUDA
  if (use_cuda) return std::make_unique<CudaBackend>(cfg, opt);
#endif
  return std::make_unique<CpuBackend>(cfg, opt, world);
}

}  // namespace podia
