#include "apps/simulate_cmd.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/rule.hpp"
#include "api/driver.hpp"
#include "apps/files.hpp"
#include "apps/out_folder.hpp"
#include "config/run_config.hpp"
#include "config/sweep_config.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/simulate.hpp"
#include "ensemble/sweep.hpp"
#include "presets/presets.hpp"
#if PODIA_HAVE_RENDER
#include "render/render.hpp"
#endif

#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {
namespace {

nlohmann::json state_json(const Instance& s) {
  return {{"t", s.t},        {"x", s.body.x},   {"y", s.body.y},         {"beta", s.body.beta},
          {"vx", s.body.vx}, {"vy", s.body.vy}, {"beta_rate", s.body.w}, {"W", s.body.W},
          {"foot_gx", s.gx}, {"foot_gy", s.gy}, {"foot_mode", s.mode},   {"foot_attached", s.att}};
}

}  // namespace

int run_simulate(const SimulateArgs& a, driver::RunOutput* outcome) {
  const std::string &preset = a.preset, &file = a.config, &out = a.out;
  const std::vector<std::string>& sets = a.sets;
  const bool images = a.images, movie = a.movie;
  check_out(out);  // before any work: a file in the way is named now, not after the run
  const SimulateConfig sc = driver::resolve_run_request({preset, file, sets});  // preset < file < --set
  const RunConfig& cfg = sc.run;
  driver::check_run_caps(cfg, a.allow_large);
  const auto lock = claim_out(out);  // one podia per folder
  if (holds_sweep(out))
    throw ConfigError("--out '" + out + "': holds a podia sweep; a run needs its own folder");
  const driver::RunOutput run = driver::simulate_run(sc);
  const SimulateResult& r = run.result;
  const analysis::RunMeasures& v = run.verdict;
  const double wall = run.wall_seconds;
  const analysis::Windows& windows = sc.windows;
  const analysis::Rule& rule = sc.rule;
  const bool failed = v.failure != analysis::Failure::none;

  // A run replaces every file of an earlier run in this folder. run.json goes first and comes
  // back last, so a folder with run.json always holds one whole run: a failure in between
  // leaves no run.json, never an old run.json beside new tables. The earlier figure and movie
  // go too (drawn again below if asked for).
  for (const char* f : kRunFiles) {
    const std::string name = f;
    if (name != "trajectory.csv" && name != "events.csv") io::remove_file(std::filesystem::path(out) / f);
  }
  OutputSet files{out};
  {
    auto& csv = files.open("trajectory.csv");
    csv << "t,x,y,beta,W";
    for (const char* col : {"theta", "l", "fa"})
      for (int n = 0; n < r.feet; ++n) csv << ',' << col << '_' << n;
    csv << '\n';
    const std::size_t cols = r.columns();
    for (std::size_t i = 0; i < r.rows(); ++i) {
      for (std::size_t k = 0; k < cols; ++k) csv << (k ? "," : "") << exact(r.samples[i * cols + k]);
      csv << '\n';
    }
  }
  {
    auto& csv = files.open("events.csv");
    csv << "t,foot,kind\n";
    for (const auto& e : r.events) csv << exact(e.t) << ',' << e.foot << ',' << to_string(e.kind) << '\n';
  }
  {
    nlohmann::json j;
    j["podia_version"] = PODIA_VERSION;
    j["command"] = "simulate";
    j["preset"] = preset;
    j["config_file"] = file;
    j["set"] = sets;
    j["parameters"] = to_json(cfg);
    j["seed"] = cfg.seed;
    j["theta0_used"] = r.theta0;
    j["dt_used"] = r.dt_used;
    j["stiffness_refinement"] = r.refine;
    j["status"] = driver::run_status(run);
    j["measures"] = analysis::to_json(v);
    j["measure"] = analysis::to_json(windows);
    j["rule"] = analysis::to_json(rule);
    j["final_state"] = state_json(r.final);
    j["events"] = r.events.size();
    j["wall_seconds"] = wall;
    files.open("run.json") << j.dump(2) << '\n';
  }
  files.commit();
#if PODIA_HAVE_RENDER
  if (images || movie) render::render_run_dir(out, movie, 2000, a.units);
#else
  (void)images;
  (void)movie;
#endif
  const std::string status =
      failed ? "failed: " + std::string(analysis::to_string(v.failure)) + " at t = " + exact(v.failure_time)
             : "ok: " + std::string(analysis::to_string(v.gait));
  if (!a.quiet)
    std::printf("podia simulate: %s t = %g, x = %.4f, y = %.4f, %zu events, %s (%.3f s) -> %s\n",
                preset.empty() ? "config" : preset.c_str(), r.final.t, r.final.body.x, r.final.body.y,
                r.events.size(), status.c_str(), wall, out.c_str());
  if (v.capped_steps > 0)
    std::fprintf(stderr, "%s\n",
                 driver::capped_warning("podia simulate", 1, v.capped_steps, "run.json measures.capped_steps")
                     .c_str());
  if (outcome) *outcome = run;
  return 0;
}

}  // namespace podia
