#include "podia/podia.hpp"

#include <cmath>
#include <limits>

#include "api/driver.hpp"
#include "config/keys.hpp"
#include "config/run_config.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia::api {

namespace {

/// Runs `f`, turning config/'s ConfigError into the public InvalidInput (same message).
template <class F>
auto checked(F&& f) {
  try {
    return f();
  } catch (const ConfigError& e) {
    throw InvalidInput(e.what());
  }
}

}  // namespace

std::vector<Key> keys() {
  std::vector<Key> out;
  for (const keys::Key& k : keys::table())
    out.push_back({k.dotted(), std::string(k.table), std::string(k.name), std::string(k.type), k.defaults,
                   keys::range_text(k), std::string(k.unit), std::string(keys::to_string(k.sweep)),
                   std::string(k.meaning)});
  return out;
}

std::string version() { return PODIA_VERSION; }

Run simulate(const SimulateOptions& o) {
  return checked([&] {
    const SimulateConfig sc = driver::resolve_run_request({o.preset, o.config, o.set});
    driver::check_run_caps(sc.run, o.allow_large);
    const driver::RunOutput run = driver::simulate_run(sc, o.progress);
    const SimulateResult& r = run.result;
    Run out;
    out.feet = r.feet;
    out.columns = {"t", "x", "y", "beta", "W"};
    for (const char* col : {"theta", "l", "fa"})
      for (int n = 0; n < r.feet; ++n) out.columns.push_back(std::string(col) + "_" + std::to_string(n));
    out.samples = r.samples;
    for (const auto& e : r.events) out.events.push_back({e.t, e.foot, std::string(to_string(e.kind))});
    const nlohmann::json status = driver::run_status(run);
    out.status = status["status"];
    out.failure = status["failure"];
    out.failure_time = status["failure_time"].is_null() ? std::numeric_limits<double>::quiet_NaN()
                                                        : status["failure_time"].get<double>();
    out.gait = status["gait"];
    const nlohmann::json measures = analysis::to_json(run.verdict);
    for (auto it = measures.begin(); it != measures.end(); ++it)
      if (it->is_number()) out.measures.emplace_back(it.key(), it->get<double>());
    out.measures_json = measures.dump();
    out.parameters_json = to_json(sc.run).dump();
    const nlohmann::json j = {{"podia_version", PODIA_VERSION},
                              {"command", "simulate"},
                              {"preset", o.preset},
                              {"config_file", o.config},
                              {"set", o.set},
                              {"parameters", to_json(sc.run)},
                              {"seed", sc.run.seed},
                              {"theta0_used", r.theta0},
                              {"dt_used", r.dt_used},
                              {"stiffness_refinement", r.refine},
                              {"status", status},
                              {"measures", measures},
                              {"measure", analysis::to_json(sc.windows)},
                              {"rule", analysis::to_json(sc.rule)},
                              {"events", r.events.size()}};
    out.json = j.dump(2);
    return out;
  });
}

SweepResult sweep(const SweepOptions& o) {
  return checked([&] {
    const driver::SweepRequest request{o.preset,    o.config,  o.config_text, o.set,  o.isa,
                                       o.precision, o.backend, o.threads,     o.chunk};
    const driver::SweepOutput s = driver::run_sweep(request, o.progress, o.allow_large);
    SweepResult out;
    out.results_csv = driver::results_csv(s.prepared.spec, s.runs);
    out.cells_csv = driver::cells_csv(s.prepared.spec, s.findings.cells);
    out.metadata_json = s.metadata.dump(2);
    out.runs = std::int64_t(s.runs.size());
    out.cells = std::int64_t(s.findings.cells.size());
    out.failed = s.findings.summary["failed"];
    out.bounce = s.findings.summary["bounce"];
    out.crawl = s.findings.summary["crawl"];
    return out;
  });
}

BoundaryResult boundary(const BoundaryOptions& o) {
  return checked([&] {
    const driver::BoundaryRequest request{o.preset,    o.config,  o.config_text, o.set,  o.isa,
                                          o.precision, o.backend, o.threads,     o.chunk};
    std::function<void(int, std::int64_t)> progress;
    if (o.progress) progress = [&](int, std::int64_t done) { o.progress(done, 0); };
    const driver::BoundaryOutput b = driver::run_boundary(request, progress, o.allow_large);
    const BoundarySpec& spec = b.prepared.spec;
    BoundaryResult out;
    out.outer = spec.has_outer() ? spec.grid.axes.front().name : "";
    out.inner = spec.inner().name;
    for (const podia::Crossing& x : b.result.crossings)
      out.crossings.push_back({spec.has_outer() ? spec.grid.axes.front().values[std::size_t(x.column)] : 0.0,
                               x.kind, x.estimate, x.lo, x.hi, x.probes, x.note});
    for (const podia::BoundaryFit& f : b.result.fits)
      out.fits.push_back({f.kind, f.curve.slope, f.curve.slope - 1.96 * f.slope_se,
                          f.curve.slope + 1.96 * f.slope_se, f.curve.intercept,
                          f.curve.intercept - 1.96 * f.intercept_se,
                          f.curve.intercept + 1.96 * f.intercept_se, f.curve.points});
    out.boundary_csv = b.tables.boundary_csv;
    out.probes_csv = b.tables.probes_csv;
    out.results_csv = b.tables.results_csv;
    out.metadata_json = b.metadata.dump(2);
    out.runs = b.result.runs;
    out.grid_runs = spec.grid_runs();
    return out;
  });
}

}  // namespace podia::api
