#include "api/driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "config/boundary_config.hpp"
#include "config/sweep_config.hpp"
#include "ensemble/distributed.hpp"
#include "io/io.hpp"
#include "io/results_io.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia::driver {

namespace fs = std::filesystem;

namespace {
std::string human_bytes(double b) {
  const char* unit[] = {"B", "KB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (b >= 1000 && u < 5) {
    b /= 1000;
    ++u;
  }
  char s[32];
  std::snprintf(s, sizeof s, "%.3g %s", b, unit[u]);
  return s;
}
std::string sci(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", v);
  return s;
}
std::string human_time(double seconds) {
  char s[48];
  if (seconds < 120)
    std::snprintf(s, sizeof s, "%.3g s", seconds);
  else if (seconds < 7200)
    std::snprintf(s, sizeof s, "%.3g min", seconds / 60);
  else if (seconds < 2 * 86400)
    std::snprintf(s, sizeof s, "%.3g h", seconds / 3600);
  else
    std::snprintf(s, sizeof s, "%.3g days", seconds / 86400);
  return s;
}
/// Every digit of v, or nothing for NaN (boundary.csv's cells).
std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

std::string describe(const Estimate& e) {
  return sci(e.run_steps) + " integrator steps (about " +
         human_time(e.run_steps * e.step_cost / kRunStepsPerCoreSecond) + " on one core) and " +
         human_bytes(e.bytes) + " of memory";
}

std::string capped_warning(const std::string& who, std::int64_t runs, std::int64_t steps,
                           const std::string& where) {
  return who + ": warning: " + std::to_string(runs) + " run(s) had " + std::to_string(steps) +
         " step(s) with more events than model.max_events: those events were applied at the step's end, "
         "first order (" +
         where +
         "). Many feet: lower model.dt or raise model.max_events; a "
         "foot sliding on its push/pull switch reaches any cap (docs/model.md, section 6)";
}

void check_estimate(const std::string& what, const Estimate& e, double max_steps, double max_bytes,
                    bool allow_large) {
  if (allow_large) return;
  const bool steps_over = !(e.run_steps <= max_steps), bytes_over = !(e.bytes <= max_bytes);  // NaN is over
  if (!steps_over && !bytes_over) return;
  throw ConfigError(what + ": estimated " + describe(e) + ", over the cap of " + sci(max_steps) +
                    " steps and " + human_bytes(max_bytes) + "; pass --allow-large to run it anyway");
}

void check_fits_memory(const std::string& what, const Estimate& e) {
  const double have = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
  if (have > 0 && !(e.bytes <= have))  // NaN is over
    throw ConfigError(what + ": needs about " + human_bytes(e.bytes) +
                      " of memory, more than this machine has (" + human_bytes(have) +
                      "); --allow-large lifts the caps, not the memory");
}

Estimate sweep_estimate(const SweepSpec& spec) {
  const double runs = double(spec.runs());
  const double steps = std::ldexp(spec.base.t_end / spec.base.dt, spec.runs() > 0 ? spec.make(0).refine : 0);
  return {runs * steps, runs * double(sizeof(analysis::RunMeasures)), step_cost(spec.base.model.feet)};
}

void check_sweep_caps(const SweepSpec& spec, bool allow_large) {
  const std::string what = "sweep of " + std::to_string(spec.runs()) + " runs";
  check_estimate(what, sweep_estimate(spec), 1e11, 8e9, allow_large);
  check_fits_memory(what, sweep_estimate(spec));
}

void check_run_caps(const RunConfig& cfg, bool allow_large) {
  // samples kept in memory until written: (t_end / sample_dt + 1) rows of 5 + 3N doubles
  const double rows = std::floor(cfg.t_end / cfg.sample_dt) + 1;
  const double steps = std::ldexp(cfg.t_end / cfg.dt, stiffness_refinement(cfg));
  const double bytes = rows * double(5 + 3 * cfg.model.feet) * 8.0;
  char t_end[32];
  std::snprintf(t_end, sizeof t_end, "%.17g", cfg.t_end);
  const Estimate e{2 * steps, bytes, step_cost(cfg.model.feet)};
  check_estimate(std::string("simulate of t_end = ") + t_end, e, 2e9, 4e9, allow_large);
  check_fits_memory(std::string("simulate of t_end = ") + t_end, e);
}

void check_boundary_caps(const BoundarySpec& spec, bool allow_large) {
  // the scan's probes, and bisection's: a few crossings a column, log2(grid points) probes each
  const double per_probe = double(spec.starts);
  const double probes =
      double(spec.columns()) *
      (double(spec.scan.size()) + 4.0 * std::ceil(std::log2(double(spec.inner_points()) + 1)));
  const double runs = probes * per_probe;
  const double steps = std::ldexp(spec.grid.base.t_end / spec.grid.base.dt,
                                  spec.grid.runs() > 0 ? spec.grid.make(0).refine : 0);
  const Estimate e{runs * steps, runs * 2.0 * double(sizeof(analysis::RunMeasures)),
                   step_cost(spec.grid.base.model.feet)};
  check_estimate("boundary search of about " + sci(runs) + " runs", e, 1e11, 8e9, allow_large);
  check_fits_memory("boundary search of about " + sci(runs) + " runs", e);
}

namespace {

/// The flags that say where to run (none changes a result), checked.
EngineOptions engine_options(const SweepRequest& r) {
  EngineOptions opt;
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
  if (r.threads < 0 || r.threads > max_threads)
    throw ConfigError("--threads " + std::to_string(r.threads) + ": must be 1 to " +
                      std::to_string(max_threads));
  opt.threads = r.threads > 0
                    ? r.threads
                    : int(std::clamp(std::thread::hardware_concurrency(), 1u, unsigned(max_threads)));
  if (r.chunk < 1 || r.chunk > max_chunk)
    throw ConfigError("--chunk " + std::to_string(r.chunk) + ": must be 1 to " + std::to_string(max_chunk));
  opt.chunk = r.chunk;
  return opt;
}

/// Where a relative initial_states_file is found: beside the config file (or here).
std::string base_dir_of(const SweepRequest& r) {
  const std::string d = r.config.empty() ? "." : fs::path(r.config).parent_path().string();
  return d.empty() ? "." : d;
}

/// The request's config as TOML text: its file read once (io::read_input), or the text it
/// gave; `origin` names it in messages. A file is recorded by content in `inputs["config"]`.
struct ConfigText {
  std::string text, origin;
  bool given = false;
};
ConfigText config_text(const SweepRequest& r) {
  if (!r.config.empty()) return {io::read_input(r.config, "the config", io::kConfigBytes), r.config, true};
  return {r.config_text, "config", !r.config_text.empty()};
}
void record_config(const SweepRequest& r, const ConfigText& c, SweepSpec& spec) {
  if (!r.config.empty()) spec.inputs["config"] = {{"file", r.config}, {"fnv1a64", io::fnv1a64_hex(c.text)}};
}

}  // namespace

PreparedSweep prepare_sweep(const SweepRequest& r) {
  EngineOptions opt = engine_options(r);  // the flags first: nothing is read for a refused one
  const ConfigText c = config_text(r);
  const toml::table doc =
      c.given ? sweep_table_text(r.preset, c.text, c.origin, r.sets) : sweep_table(r.preset, "", r.sets);
  PreparedSweep p{parse_sweep(doc, base_dir_of(r)), opt};
  record_config(r, c, p.spec);
  return p;
}

PreparedBoundary prepare_boundary(const BoundaryRequest& r) {
  EngineOptions opt = engine_options(r);
  const ConfigText c = config_text(r);
  const toml::table doc = c.given ? boundary_table_text(r.preset, c.text, c.origin, r.sets)
                                  : boundary_table(r.preset, "", r.sets);
  PreparedBoundary p{parse_boundary(doc, base_dir_of(r)), opt};
  record_config(r, c, p.spec.grid);
  return p;
}

BoundaryTables boundary_tables(const BoundarySpec& spec, const BoundaryResult& R) {
  const SweepSpec& g = spec.grid;
  const int K = spec.starts;
  BoundaryTables t;
  t.results_csv = results_header(g);
  t.probes_csv = cells_header(g);
  for (const auto& [cell, runs] : R.probes) {
    for (std::size_t k = 0; k < runs.size(); ++k)
      append_result(t.results_csv, g, cell * g.states + std::int64_t(k), runs[k]);
    append_cell(t.probes_csv, g, cell, analysis::cell_stats(runs));
  }
  const std::string outer = spec.has_outer() ? g.axes.front().name : "";
  t.boundary_csv = (outer.empty() ? "" : outer + ",") +
                   "kind,estimate,interval_lo,interval_hi,bracket_lo,bracket_hi,probes,runs,note\n";
  t.crossings = nlohmann::json::array();
  auto jnum = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  for (const Crossing& x : R.crossings) {
    const double ov = spec.has_outer() ? g.axes.front().values[std::size_t(x.column)] : 0.0;
    if (!outer.empty()) t.boundary_csv += num(ov) + ",";
    t.boundary_csv += x.kind + "," + num(x.estimate) + "," + num(x.lo) + "," + num(x.hi) + "," +
                      num(x.bracket_lo) + "," + num(x.bracket_hi) + "," + std::to_string(x.probes) + "," +
                      std::to_string(std::int64_t(x.probes) * K + x.extra_runs) + "," + x.note + "\n";
    nlohmann::json c = {{"kind", x.kind},
                        {"estimate", jnum(x.estimate)},
                        {"interval", {jnum(x.lo), jnum(x.hi)}},
                        {"bracket", {jnum(x.bracket_lo), jnum(x.bracket_hi)}},
                        {"probes", x.probes}};
    if (!outer.empty()) c[outer] = ov;
    if (!x.note.empty()) c["note"] = x.note;
    t.crossings.push_back(c);
  }
  t.fits = nlohmann::json::array();
  for (const BoundaryFit& f : R.fits) t.fits.push_back(to_json(f));
  return t;
}

nlohmann::json boundary_metadata(const BoundaryRequest& r, const BoundarySpec& spec, const Backend& backend,
                                 const BoundaryResult& R, const BoundaryTables& tables,
                                 std::int64_t resumed_runs, double wall_seconds, double integrate_seconds,
                                 std::int64_t integrated) {
  nlohmann::json j = spec.to_json();
  j["podia_version"] = PODIA_VERSION;
  j["seed"] = spec.grid.base.seed;
  j["config_file"] = r.config;
  j["preset"] = r.preset;
  j["set"] = r.sets;
  j.update(backend.describe());
  j["precision"] = r.precision;
  j["rounds"] = R.rounds;
  j["probe_runs"] = R.runs;
  j["probes"] = R.probes.size();
  j["grid_runs"] = spec.grid_runs();
  j["run_ratio"] = R.runs > 0 ? double(spec.grid_runs()) / double(R.runs) : 0.0;
  j["resumed_runs"] = resumed_runs;
  j["wall_seconds"] = wall_seconds;
  j["runs_per_second"] = integrate_seconds > 0 ? double(integrated) / integrate_seconds : 0.0;
  j["column_runs"] = R.column_runs;
  j["crossings"] = tables.crossings;
  j["fits"] = tables.fits;
  return j;
}

BoundaryOutput run_boundary(const BoundaryRequest& r, const std::function<void(int, std::int64_t)>& progress,
                            bool allow_large) {
  BoundaryOutput out{prepare_boundary(r), {}, {}, {}};
  const BoundarySpec& spec = out.prepared.spec;
  check_boundary_caps(spec, allow_large);
  const std::unique_ptr<Backend> backend =
      make_backend(r.backend, spec.grid.engine(), out.prepared.opt, Distributed{}, spec.grid.groups());
  const auto t0 = std::chrono::steady_clock::now();
  double integrate_seconds = 0;
  std::int64_t integrated = 0;
  int round = 0;
  const RoundRunner runner = [&](const std::vector<std::int64_t>& runs) {
    std::vector<analysis::RunMeasures> measures(runs.size());
    const auto r0 = std::chrono::steady_clock::now();
    std::int64_t done = 0;
    backend->run(
        0, std::int64_t(runs.size()), [&](std::int64_t i) { return spec.grid.make(runs[std::size_t(i)]); },
        [&](std::int64_t first, std::span<const analysis::RunMeasures> block) {
          std::copy(block.begin(), block.end(), measures.begin() + first);
          done += std::int64_t(block.size());
          if (progress) progress(round, integrated + done);
        });
    integrate_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    integrated += std::int64_t(runs.size());
    ++round;
    return measures;
  };
  out.result = find_boundaries(spec, runner);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.tables = boundary_tables(spec, out.result);
  out.metadata =
      boundary_metadata(r, spec, *backend, out.result, out.tables, 0, wall, integrate_seconds, integrated);
  return out;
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
  std::int64_t capped_runs = 0, capped_steps = 0;
  for (const auto& m : runs) capped_runs += m.capped_steps > 0, capped_steps += m.capped_steps;
  f.summary = {{"failed", failed},
               {"bounce", bounced},
               {"crawl", std::int64_t(runs.size()) - failed - bounced},
               {"capped_runs", capped_runs},
               {"capped_steps", capped_steps}};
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

SweepOutput run_sweep(const SweepRequest& r, const std::function<void(std::int64_t, std::int64_t)>& progress,
                      bool allow_large) {
  SweepOutput out{prepare_sweep(r), {}, {}, {}};
  const SweepSpec& spec = out.prepared.spec;
  check_sweep_caps(spec, allow_large);
  const std::int64_t total = spec.runs();
  const std::unique_ptr<Backend> backend =
      make_backend(r.backend, spec.engine(), out.prepared.opt, Distributed{}, spec.groups());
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

RunOutput simulate_run(const SimulateConfig& sc, const std::function<void(double, double)>& progress) {
  RunOutput o{sc, {}, {}, 0};
  const RunConfig& cfg = sc.run;
  const auto t0 = std::chrono::steady_clock::now();
  std::function<void(double)> on_sample;
  if (progress) on_sample = [&](double t) { progress(t, cfg.t_end); };
  o.result = simulate(cfg, 0, sc.rule, on_sample);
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
