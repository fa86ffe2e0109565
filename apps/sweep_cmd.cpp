#include "apps/sweep_cmd.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "analysis/cells.hpp"
#include "apps/files.hpp"
#include "apps/progress.hpp"
#include "ensemble/distributed.hpp"
#include "ensemble/results_io.hpp"
#include "ensemble/sweep.hpp"

#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)
#if PODIA_HAVE_RENDER
#include "render/render.hpp"
#endif
#if PODIA_HAVE_CUDA
#include "cuda/backend.hpp"
#endif

namespace podia {

namespace fs = std::filesystem;

int run_sweep(const SweepArgs& a, SweepOutcome* outcome) {
  const toml::table doc = sweep_table(a.preset, a.config, a.sets);
  const std::string base_dir = a.config.empty() ? "." : fs::path(a.config).parent_path().string();
  const SweepSpec spec = parse_sweep(doc, base_dir.empty() ? "." : base_dir);
  EngineOptions opt;
  try {
    opt.isa = parse_isa(a.isa);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (a.precision == "double") opt.precision = Precision::f64;
  else if (a.precision == "float") opt.precision = Precision::f32;
  else throw ConfigError("--precision '" + a.precision + "': must be double or float");
  opt.threads = a.threads > 0 ? a.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  if (a.chunk < 1) throw ConfigError("--chunk: must be >= 1");
  opt.chunk = a.chunk;
  const EngineConfig ecfg = spec.engine();
  const std::int64_t total = spec.runs();
  // --backend: the CUDA backend integrates in double precision, one GPU thread a run.
  bool use_cuda = false;
  if (a.backend == "cuda" || a.backend == "auto") {
#if PODIA_HAVE_CUDA
    std::string why;
    const bool gpu = cuda::cuda_available(&why);
    if (a.backend == "cuda" && !gpu) throw ConfigError("--backend cuda: " + why);
    if (a.backend == "cuda" && opt.precision != Precision::f64)
      throw ConfigError("--backend cuda: runs in double precision only (drop --precision float)");
    use_cuda = gpu && opt.precision == Precision::f64;
#else
    if (a.backend == "cuda")
      throw ConfigError("--backend cuda: this podia was built without CUDA (configure with -DPODIA_WITH_CUDA=ON where nvcc is installed)");
#endif
  } else if (a.backend != "cpu") {
    throw ConfigError("--backend '" + a.backend + "': must be cpu, cuda or auto");
  }
  const Distributed world = Distributed::world();
  if (world.size > 1 && use_cuda) {  // MPI ranks integrate on their CPUs (for now)
    if (a.backend == "cuda") throw ConfigError("--backend cuda: not with several MPI ranks (use --backend cpu)");
    use_cuda = false;
  }
  check_same_everywhere(sweep_key(spec, opt.precision));  // before anything is written
  if (!world.root()) {
    // another rank of an MPI job: integrate the blocks rank 0 hands out; write nothing
    run_distributed(ecfg, opt, 0, 0, [&](std::int64_t r) { return spec.make(r); }, {});
    return 0;
  }

  const fs::path dir(a.out);
  const fs::path partial = dir / ".results.csv.partial";
  const fs::path final_results = dir / "results.csv";
  std::vector<analysis::RunMeasures> all;
  if (a.resume) {
    if (fs::exists(partial)) all = read_results(partial.string(), spec);
    else if (fs::exists(final_results)) all = read_results(final_results.string(), spec);
    if (std::int64_t(all.size()) > total) throw ConfigError("--resume: " + dir.string() + " holds more runs than this sweep has");
  } else if (fs::exists(final_results) || fs::exists(partial)) {
    throw ConfigError("--out '" + a.out + "': already holds a sweep (use --resume, or another folder)");
  }
  const std::int64_t skip = std::int64_t(all.size());
  fs::create_directories(dir);
  {
    // the partial results: rewritten from what was kept, then appended block by block
    std::ofstream p(partial, std::ios::trunc);
    std::string text = results_header(spec);
    for (std::int64_t r = 0; r < skip; ++r) append_result(text, spec, r, all[std::size_t(r)]);
    p << text;
    if (!p) throw std::runtime_error("cannot write " + partial.string());
  }
  all.reserve(std::size_t(total));
  Progress progress(total, a.quiet, skip);
  std::ofstream p(partial, std::ios::app);
  const auto make = [&](std::int64_t r) { return spec.make(r); };
  const auto on_block = [&](std::int64_t first, std::span<const analysis::RunMeasures> block) {
    std::string text;
    for (std::size_t i = 0; i < block.size(); ++i) append_result(text, spec, first + std::int64_t(i), block[i]);
    p << text;
    p.flush();  // a checkpoint: every row here is whole
    all.insert(all.end(), block.begin(), block.end());
    progress.advance(std::int64_t(block.size()));
  };
#if PODIA_HAVE_CUDA
  if (use_cuda) cuda::run_ensemble_cuda(ecfg, skip, total - skip, make, on_block);
  else
#endif
    run_distributed(ecfg, opt, skip, total - skip, make, on_block);  // run_ensemble with one rank
  p.close();
  const double wall = progress.elapsed();

  // cells and limits
  std::vector<analysis::CellStats> cells(std::size_t(spec.cells()));
  std::string cells_text = cells_header(spec);
  for (std::int64_t c = 0; c < spec.cells(); ++c) {
    cells[std::size_t(c)] = analysis::cell_stats(std::span<const analysis::RunMeasures>(
        all.data() + c * spec.states, std::size_t(spec.states)));
    append_cell(cells_text, spec, c, cells[std::size_t(c)]);
  }
  nlohmann::json j = spec.to_json();
  j["podia_version"] = PODIA_VERSION;
  j["seed"] = spec.base.seed;
  j["config_file"] = a.config;
  j["preset"] = a.preset;
  j["set"] = a.sets;
  j["backend"] = use_cuda ? "cuda" : "cpu";
#if PODIA_HAVE_CUDA
  if (use_cuda) j["device"] = cuda::device_description();
#endif
  j["isa"] = to_string(opt.isa);
  j["precision"] = a.precision;
  j["lanes"] = lane_width(opt.isa, opt.precision);
  j["threads"] = opt.threads;
  if (world.size > 1) j["ranks"] = world.size;  // MPI ranks, each with `threads` threads
  j["chunk"] = opt.chunk;
  j["resumed_runs"] = skip;
  j["wall_seconds"] = wall;
  j["runs_per_second"] = wall > 0 ? double(total - skip) / wall : 0.0;
  std::int64_t failed = 0, bounced = 0;
  for (const auto& m : all) {
    failed += m.failure != analysis::Failure::none;
    bounced += m.gait == analysis::Gait::bounce;
  }
  j["summary"] = {{"failed", failed}, {"bounce", bounced}, {"crawl", total - failed - bounced}};
  const bool grid2 = spec.perturb == Perturb::none && spec.axes.size() == 2;
  if (grid2) {
    const analysis::Limits L = analysis::stability_limits(spec.axes[0].values, spec.axes[1].values, cells);
    j["limits"] = {{"along", spec.axes[0].name}, {"limited", spec.axes[1].name},
                   {"lower", analysis::to_json(L.lower)}, {"upper", analysis::to_json(L.upper)},
                   {"boundary", analysis::to_json(L.boundary)}};
  }
  OutputSet files{dir};
  files.open("cells.csv") << cells_text;
  files.open("sweep.json") << j.dump(2) << '\n';
  files.commit();
  fs::rename(partial, final_results);
#if PODIA_HAVE_RENDER
  if (a.images) render::render_sweep_dir(dir.string());
#endif
  if (!a.quiet) {
    const std::string ranks = world.size > 1 ? " x " + std::to_string(world.size) + " ranks" : "";
    std::printf("podia sweep: %lld runs (%lld cells x %d) in %.2f s, %.0f runs/s, %s x%d lanes, %d threads%s: "
                "%lld failed, %lld bounce -> %s\n",
                (long long)total, (long long)spec.cells(), spec.states, wall, j["runs_per_second"].get<double>(),
                use_cuda ? "cuda" : to_string(opt.isa).c_str(), use_cuda ? 1 : lane_width(opt.isa, opt.precision),
                opt.threads, ranks.c_str(), (long long)failed,
                (long long)bounced, a.out.c_str());
    if (grid2) {
      const auto& up = j["limits"]["upper"];
      if (!up["slope"].is_null())
        std::printf("  upper %s limit vs %s: slope %.3f (r2 %.3f, %d points)\n", spec.axes[1].name.c_str(),
                    spec.axes[0].name.c_str(), up["slope"].get<double>(), up["r2"].is_null() ? 0.0 : up["r2"].get<double>(),
                    up["points"].get<int>());
    }
  }
  if (outcome) {
    outcome->summary = j;
    outcome->cells = std::move(cells);
    outcome->runs = std::move(all);
  }
  return 0;
}

}  // namespace podia
