#include "apps/simulate_cmd.hpp"

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/files.hpp"
#include "config/run_config.hpp"
#include "config/sweep_config.hpp"
#include "ensemble/simulate.hpp"
#include "presets/presets.hpp"
#if PODIA_HAVE_RENDER
#include "render/render.hpp"
#endif

#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {
namespace {

nlohmann::json state_json(const Instance& s) {
  return {{"t", s.t},
          {"x", s.body.x},
          {"y", s.body.y},
          {"beta", s.body.beta},
          {"vx", s.body.vx},
          {"vy", s.body.vy},
          {"beta_rate", s.body.w},
          {"W", s.body.W},
          {"foot_gx", s.gx},
          {"foot_gy", s.gy},
          {"foot_mode", s.mode},
          {"foot_attached", s.att}};
}

std::string fail_name(double bits) {
  const int b = int(bits);
  if (b & fail_nonfinite) return "nonfinite";
  if (b & fail_touch) return "touch";
  if (b & fail_tilt) return "tilt";
  return "none";
}

}  // namespace

int run_simulate(const SimulateArgs& a) {
  const std::string &preset = a.preset, &file = a.config, &out = a.out;
  const std::vector<std::string>& sets = a.sets;
  const bool images = a.images, movie = a.movie;
  const SimulateConfig sc = resolve_simulate(run_table(preset, file, sets));  // preset < file < --set
  const RunConfig& cfg = sc.run;
  const auto t0 = std::chrono::steady_clock::now();
  const SimulateResult r = simulate(cfg, 0, sc.rule);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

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
    j["status"] = {{"failed", r.final.fail != 0},
                   {"failure", fail_name(r.final.fail)},
                   {"failure_time", r.final.fail != 0 ? nlohmann::json(r.final.fail_time) : nlohmann::json()}};
    j["final_state"] = state_json(r.final);
    j["events"] = r.events.size();
    j["wall_seconds"] = wall;
    files.open("run.json") << j.dump(2) << '\n';
  }
  files.commit();
#if PODIA_HAVE_RENDER
  if (images || movie) render::render_run_dir(out, movie);
#else
  (void)images;
  (void)movie;
#endif
  if (!a.quiet) std::printf("podia simulate: %s t = %g, x = %.4f, y = %.4f, %zu events, %s (%.3f s) -> %s\n",
              preset.empty() ? "config" : preset.c_str(), r.final.t, r.final.body.x, r.final.body.y,
              r.events.size(), r.final.fail != 0 ? ("failed: " + fail_name(r.final.fail)).c_str() : "ok", wall,
              out.c_str());
  return 0;
}


}  // namespace podia
