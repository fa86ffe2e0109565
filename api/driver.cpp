#include "api/driver.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "config/sweep_config.hpp"
#include "ensemble/distributed.hpp"
#include "io/results_io.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia::driver {

namespace fs = std::filesystem;

PreparedSweep prepare_sweep(const SweepRequest& r) {
  const std::vector<std::string>& sets = r.sets;
  const toml::table doc = !r.config.empty() || r.config_text.empty()
                              ? sweep_table(r.preset, r.config, sets)
                              : sweep_table_text(r.preset, r.config_text, "config", sets);
  // a relative initial_states_file is found beside the config file (or here)
  const std::string base_dir = r.config.empty() ? "." : fs::path(r.config).parent_path().string();
  PreparedSweep p{parse_sweep(doc, base_dir.empty() ? "." : base_dir), {}};
  EngineOptions& opt = p.opt;
  try {
    opt.isa = parse_isa(r.isa);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (r.precision == "double")
    opt.precision = Precision::f64;
  else if (r.precision == "float")
    opt.precision = Precision::f32;
  else
    throw ConfigError("--precision '" + r.precision + "': must be double or float");
  if (r.threads < 0) throw ConfigError("--threads: must be >= 1");
  opt.threads = r.threads > 0 ? r.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  if (r.chunk < 1) throw ConfigError("--chunk: must be >= 1");
  opt.chunk = r.chunk;
  return p;
}

SweepFindings analyse_sweep(const SweepSpec& spec, std::span<const analysis::RunMeasures> runs) {
  SweepFindings f;
  f.cells.resize(std::size_t(spec.cells()));
  for (std::int64_t c = 0; c < spec.cells(); ++c)
    f.cells[std::size_t(c)] =
        analysis::cell_stats(runs.subspan(std::size_t(c * spec.states), std::size_t(spec.states)));
  std::int64_t failed = 0, bounced = 0;
  for (const auto& m : runs) {
    failed += m.failure != analysis::Failure::none;
    bounced += m.gait == analysis::Gait::bounce;
  }
  f.summary = {
      {"failed", failed}, {"bounce", bounced}, {"crawl", std::int64_t(runs.size()) - failed - bounced}};
  if (spec.perturb == Perturb::none && spec.axes.size() == 2) {
    const analysis::Limits L = analysis::stability_limits(spec.axes[0].values, spec.axes[1].values, f.cells);
    f.curves = L;
    f.limits = {{"along", spec.axes[0].name},
                {"limited", spec.axes[1].name},
                {"lower", analysis::to_json(L.lower)},
                {"upper", analysis::to_json(L.upper)},
                {"boundary", analysis::to_json(L.boundary)}};
  }
  return f;
}

nlohmann::json sweep_metadata(const SweepRequest& r, const SweepSpec& spec, const Backend& backend,
                              const SweepFindings& f, std::int64_t resumed_runs, double wall_seconds) {
  nlohmann::json j = spec.to_json();
  j["podia_version"] = PODIA_VERSION;
  j["seed"] = spec.base.seed;
  j["config_file"] = r.config;
  j["preset"] = r.preset;
  j["set"] = r.sets;
  j.update(backend.describe());  // backend, isa, lanes, threads, chunk (ranks, device)
  j["precision"] = r.precision;
  j["resumed_runs"] = resumed_runs;
  j["wall_seconds"] = wall_seconds;
  j["runs_per_second"] = wall_seconds > 0 ? double(spec.runs() - resumed_runs) / wall_seconds : 0.0;
  j["summary"] = f.summary;
  if (!f.limits.is_null()) j["limits"] = f.limits;
  return j;
}

std::string results_csv(const SweepSpec& spec, std::span<const analysis::RunMeasures> runs) {
  std::string text = results_header(spec);
  for (std::size_t r = 0; r < runs.size(); ++r) append_result(text, spec, std::int64_t(r), runs[r]);
  return text;
}

std::string cells_csv(const SweepSpec& spec, std::span<const analysis::CellStats> cells) {
  std::string text = cells_header(spec);
  for (std::size_t c = 0; c < cells.size(); ++c) append_cell(text, spec, std::int64_t(c), cells[c]);
  return text;
}

SweepOutput run_sweep(const SweepRequest& r,
                      const std::function<void(std::int64_t, std::int64_t)>& progress) {
  SweepOutput out{prepare_sweep(r), {}, {}, {}};
  const SweepSpec& spec = out.prepared.spec;
  const std::int64_t total = spec.runs();
  const std::unique_ptr<Backend> backend =
      make_backend(r.backend, spec.engine(), out.prepared.opt, Distributed{});
  out.runs.reserve(std::size_t(total));
  const auto t0 = std::chrono::steady_clock::now();
  backend->run(
      0, total, [&](std::int64_t run) { return spec.make(run); },
      [&](std::int64_t, std::span<const analysis::RunMeasures> block) {
        out.runs.insert(out.runs.end(), block.begin(), block.end());
        if (progress) progress(std::int64_t(out.runs.size()), total);
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.findings = analyse_sweep(spec, out.runs);
  out.metadata = sweep_metadata(r, spec, *backend, out.findings, 0, wall);
  return out;
}

SimulateConfig resolve_run_request(const RunRequest& r) {
  return resolve_simulate(run_table(r.preset, r.config, r.sets));  // preset < file < --set
}

RunOutput simulate_run(const SimulateConfig& sc) {
  RunOutput o{sc, {}, {}, 0};
  const RunConfig& cfg = sc.run;
  const auto t0 = std::chrono::steady_clock::now();
  o.result = simulate(cfg, 0, sc.rule);
  RunInput in;
  in.model = cfg.model;
  in.initial = initial_state(cfg, o.result.theta0);
  in.refine = o.result.refine;
  run_ensemble(
      engine_config(cfg, sc.windows, sc.rule), {Isa::scalar, Precision::f64, 1, 1}, 0, 1,
      [&](std::int64_t) { return in; },
      [&](std::int64_t, std::span<const analysis::RunMeasures> b) { o.verdict = b[0]; });
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

namespace {

std::string fail_name(double bits) {
  const int b = int(bits);
  if (b & fail_nonfinite) return "nonfinite";
  if (b & fail_touch) return "touch";
  if (b & fail_tilt) return "tilt";
  return "none";
}

}  // namespace

nlohmann::json run_status(const RunOutput& o) {
  const analysis::RunMeasures& v = o.verdict;
  const bool failed = v.failure != analysis::Failure::none;
  // the sweep's verdict (same engine, windows and rule as a one-run sweep), and what the
  // integrator itself stopped on (clauses a, b, d; the stall clause c needs the windows)
  return {{"status", failed ? "failed" : "ok"},
          {"failed", failed},
          {"failure", std::string(analysis::to_string(v.failure))},
          {"failure_time", failed ? nlohmann::json(v.failure_time) : nlohmann::json()},
          {"gait", std::string(analysis::to_string(v.gait))},
          {"integrator_stop", fail_name(o.result.final.fail)}};
}

}  // namespace podia::driver
