/// The `podia` command line: `podia simulate` (one run, the scalar reference path) and
/// `podia sweep` (ensembles on SIMD lanes and threads).
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/files.hpp"
#include "apps/sweep_cmd.hpp"
#if PODIA_HAVE_RENDER
#include "render/render.hpp"
#endif
#include "config/run_config.hpp"
#include "ensemble/distributed.hpp"
#include "ensemble/simulate.hpp"
#include "presets/presets.hpp"

#ifndef PODIA_VERSION
#define PODIA_VERSION "unknown"
#endif

namespace {

using podia::ConfigError;

/// preset, then file, then --set: later sources override earlier ones.
toml::table layered_config(const std::string& preset, const std::string& file, const std::vector<std::string>& sets) {
  toml::table t;
  if (!preset.empty()) {
    const auto text = podia::presets::run_preset(preset);
    if (!text) {
      std::string names;
      for (auto n : podia::presets::run_preset_names()) names += (names.empty() ? "" : ", ") + std::string(n);
      throw ConfigError("--preset '" + preset + "': unknown (known: " + names + ")");
    }
    t = podia::parse_toml(*text, "preset " + preset);
  }
  if (!file.empty()) podia::merge_into(t, podia::parse_toml_file(file));
  for (const auto& s : sets) podia::apply_set(t, s);
  return t;
}

nlohmann::json state_json(const podia::Instance& s) {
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
  if (b & podia::fail_nonfinite) return "nonfinite";
  if (b & podia::fail_touch) return "touch";
  if (b & podia::fail_tilt) return "tilt";
  return "none";
}

int run_simulate(const std::string& preset, const std::string& file, const std::vector<std::string>& sets,
                 const std::string& out, bool images, bool movie) {
  const toml::table table = layered_config(preset, file, sets);
  const podia::RunConfig cfg = podia::resolve_run(table);
  const auto t0 = std::chrono::steady_clock::now();
  const podia::SimulateResult r = podia::simulate(cfg);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  podia::OutputSet files{out};
  {
    auto& csv = files.open("trajectory.csv");
    csv << "t,x,y,beta,W";
    for (const char* col : {"theta", "l", "fa"})
      for (int n = 0; n < r.feet; ++n) csv << ',' << col << '_' << n;
    csv << '\n';
    const std::size_t cols = r.columns();
    for (std::size_t i = 0; i < r.rows(); ++i) {
      for (std::size_t k = 0; k < cols; ++k) csv << (k ? "," : "") << podia::exact(r.samples[i * cols + k]);
      csv << '\n';
    }
  }
  {
    auto& csv = files.open("events.csv");
    csv << "t,foot,kind\n";
    for (const auto& e : r.events) csv << podia::exact(e.t) << ',' << e.foot << ',' << podia::to_string(e.kind) << '\n';
  }
  {
    nlohmann::json j;
    j["podia_version"] = PODIA_VERSION;
    j["command"] = "simulate";
    j["preset"] = preset;
    j["config_file"] = file;
    j["set"] = sets;
    j["parameters"] = podia::to_json(cfg);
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
  if (images || movie) podia::render::render_run_dir(out, movie);
#else
  (void)images;
  (void)movie;
#endif
  std::printf("podia simulate: %s t = %g, x = %.4f, y = %.4f, %zu events, %s (%.3f s) -> %s\n",
              preset.empty() ? "config" : preset.c_str(), r.final.t, r.final.body.x, r.final.body.y,
              r.events.size(), r.final.fail != 0 ? ("failed: " + fail_name(r.final.fail)).c_str() : "ok", wall,
              out.c_str());
  return 0;
}

}  // namespace

static int podia_main(int argc, char** argv) {
  CLI::App app{"podia: ensemble simulator of sea-star locomotion (Heydari et al.)"};
  app.set_version_flag("--version", PODIA_VERSION);
  app.require_subcommand(1);

  std::string preset, file, out;
  std::vector<std::string> sets;
  auto* sim = app.add_subcommand("simulate", "integrate one run; write trajectory.csv, events.csv, run.json");
  sim->add_option("--preset", preset, "a paper case: walker2, crawl, bounce, wavy-fine, wavy-long, stairs-wide, stairs-narrow");
  sim->add_option("--config", file, "a TOML file of parameter keys")->check(CLI::ExistingFile);
  sim->add_option("--set", sets, "key=value (TOML value), applied last; repeatable");
  sim->add_option("--out", out, "output folder")->required();
  bool sim_images = true, sim_movie = false;
  sim->add_flag("!--no-images", sim_images, "do not draw run.png");
  sim->add_flag("--movie", sim_movie, "also write run.mp4 (H.264; run.avi if that fails)");

  std::string render_dir;
  bool render_movie = false;
  auto* render_cmd = app.add_subcommand("render", "redraw the images of a sweep or run folder without rerunning");
  render_cmd->add_option("DIR", render_dir, "a podia sweep or podia simulate output folder")->required();
  render_cmd->add_flag("--movie", render_movie, "for a run folder, also write run.mp4");

  podia::SweepArgs sw;
  auto* sweep = app.add_subcommand("sweep", "integrate a parameter sweep or Monte Carlo study; write results.csv, cells.csv, sweep.json");
  sweep->add_option("config", sw.config, "sweep TOML file")->check(CLI::ExistingFile);
  sweep->add_option("--preset", sw.preset, "robust-ic, robust-fmax, phase-mg-fmax, phase-gamma-fmax, phase-gamma-mg");
  sweep->add_option("--set", sw.sets, "table.key=value (TOML value; a bare key means model.key), applied last; repeatable");
  sweep->add_option("--out", sw.out, "output folder")->required();
  sweep->add_option("--threads", sw.threads, "worker threads (default: every core)");
  sweep->add_option("--chunk", sw.chunk, "runs per chunk handed to a thread");
  sweep->add_option("--isa", sw.isa, "auto, scalar, sse2, avx2, avx512");
  sweep->add_option("--precision", sw.precision, "double or float");
  sweep->add_option("--backend", sw.backend, "cpu, cuda, or auto (cuda when a usable GPU is present)");
  sweep->add_flag("--resume", sw.resume, "skip the runs already written in DIR");
  sweep->add_flag("--quiet", sw.quiet, "print nothing");
  sweep->add_flag("!--no-images", sw.images, "do not draw the images");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // only sweeps are spread over MPI ranks: the other ranks leave everything else to rank 0
  if (!*sweep && !podia::Distributed::world().root()) return 0;
  try {
    if (*sim) return run_simulate(preset, file, sets, out, sim_images, sim_movie);
    if (*render_cmd) {
#if PODIA_HAVE_RENDER
      namespace fs = std::filesystem;
      if (!fs::is_directory(render_dir)) throw ConfigError("render: '" + render_dir + "' is not a folder");
      std::vector<std::string> made;
      if (fs::exists(fs::path(render_dir) / "results.csv")) made = podia::render::render_sweep_dir(render_dir);
      else if (fs::exists(fs::path(render_dir) / "trajectory.csv")) made = podia::render::render_run_dir(render_dir, render_movie);
      else throw ConfigError("render: '" + render_dir + "' holds neither a sweep (results.csv) nor a run (trajectory.csv)");
      for (const auto& f : made) std::printf("%s\n", f.c_str());
      return 0;
#else
      throw ConfigError("render: this build has no render/ (OpenCV)");
#endif
    }
    if (*sweep) {
      if (sw.config.empty() == sw.preset.empty()) throw ConfigError("sweep: give a CONFIG.toml or --preset NAME (one of them)");
      return podia::run_sweep(sw);
    }
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "podia: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "podia: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

/// Under mpirun/srun every rank runs this; `podia sweep` spreads its runs across them.
int main(int argc, char** argv) {
  try {
    podia::mpi_init(&argc, &argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "podia: error: %s\n", e.what());
    return 2;
  }
  return podia::mpi_finalize(podia_main(argc, argv));  // a failed rank aborts the whole job
}
