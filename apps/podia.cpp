/// The `podia` command line: `simulate` (one run, the scalar reference path), `sweep`
/// (ensembles on SIMD lanes, threads and MPI ranks), `boundary` (stability limits by bisection), `render`
/// (images from outputs), `reproduce` (the paper's cases beside its claims) and `converge` (a preset's
/// error against dt).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "api/driver.hpp"
#include "api/measures.hpp"
#include "apps/boundary_cmd.hpp"
#include "apps/cli.hpp"
#include "apps/converge_cmd.hpp"
#include "apps/reproduce_cmd.hpp"
#include "apps/simulate_cmd.hpp"
#include "apps/stand_cmd.hpp"
#include "apps/sweep_cmd.hpp"
#if PODIA_HAVE_RENDER
#include "render/boundary.hpp"
#include "render/render.hpp"
#endif
#include "config/keys.hpp"
#include "config/run_config.hpp"
#include "ensemble/distributed.hpp"
#include "io/io.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)
#include "presets/presets.hpp"

using podia::ConfigError;

/// --threads and --chunk: a whole number from 1 to `most` (0 and negatives are refused, not
/// read as "all cores"; more than `most` is refused, not obeyed).
static CLI::Validator count_of(long most, const std::string& hint) {
  return CLI::Validator(
      [most, hint](std::string& v) {
        try {
          std::size_t used = 0;
          const long n = std::stol(v, &used);
          if (used == v.size() && n >= 1 && n <= most) return std::string();
        } catch (const std::exception&) {
        }
        return "'" + podia::io::printable(v, 40) + "' must be a whole number from 1 to " +
               std::to_string(most) + hint;
      },
      "INT in [1, " + std::to_string(most) + "]");
}

/// An error as podia prints every one: a single line, its bytes made printable.
static void print_error(const char* what) {
  std::fprintf(stderr, "podia: error: %s\n", podia::io::printable(what).c_str());
}

namespace {

/// Every command's options, bound to its arguments; `add` declares them in the order --help lists them.
struct Commands {
  podia::SimulateArgs sa;
  std::string render_dir, render_units = "model";
  bool render_movie = false;
  podia::ReproduceArgs ra;
  podia::StandArgs st;
  bool keys_markdown = false, measures_markdown = false;
  podia::SweepArgs sw;
  podia::BoundaryArgs bd;
  podia::ConvergeArgs cv;
  CLI::App *sim = nullptr, *render = nullptr, *repro = nullptr, *stand = nullptr, *keys = nullptr,
           *measures = nullptr, *sweep = nullptr, *bnd = nullptr, *conv = nullptr;
  CLI::Option* conv_dts = nullptr;

  void add(CLI::App& app);
  void add_simulate(CLI::App& app);
  void add_render(CLI::App& app);
  void add_reproduce(CLI::App& app, const CLI::Validator& threads_check);
  void add_stand(CLI::App& app);
  void add_keys(CLI::App& app);
  void add_sweep(CLI::App& app, const CLI::Validator& threads_check, const CLI::Validator& chunk_check);
  void add_boundary(CLI::App& app, const CLI::Validator& threads_check, const CLI::Validator& chunk_check);
  void add_converge(CLI::App& app);
  /// Runs the command that was parsed; a ConfigError or another exception propagates.
  int dispatch();
};

void Commands::add(CLI::App& app) {
  const CLI::Validator threads_check =
      count_of(podia::driver::max_threads, " (leave --threads out for every core)");
  const CLI::Validator chunk_check = count_of(podia::driver::max_chunk, "");
  add_simulate(app);
  add_render(app);
  add_reproduce(app, threads_check);
  add_stand(app);
  add_keys(app);
  add_sweep(app, threads_check, chunk_check);
  add_boundary(app, threads_check, chunk_check);
  add_converge(app);
}

void Commands::add_simulate(CLI::App& app) {
  sim = app.add_subcommand("simulate", "integrate one run; write trajectory.csv, events.csv, run.json");
  sim->add_option("--preset", sa.preset,
                  "a run preset: " + podia::presets::joined(podia::presets::run_preset_names()));
  sim->add_option("--config", sa.config, "a TOML file of parameter keys")->check(CLI::ExistingFile);
  sim->add_option("--set", sa.sets, "key=value (TOML value), applied last; repeatable");
  sim->add_option("--out", sa.out, "output folder")->required();
  sim->add_flag("!--no-images", sa.images, "do not draw run.png");
  sim->add_flag("--movie", sa.movie, "also write run.mp4 (H.264; run.avi if that fails)");
  sim->add_flag("--allow-large", sa.allow_large,
                "run even when the estimated steps or memory are over the caps");
  sim->add_option("--units", sa.units,
                  "label run.png in model units or in the paper's Table 1 units (asterias: mm, s, mN; "
                  "docs/model.md)")
      ->check(CLI::IsMember({"model", "asterias"}));
}

void Commands::add_render(CLI::App& app) {
  render = app.add_subcommand("render", "redraw the images of a sweep or run folder without rerunning");
  render->add_option("DIR", render_dir, "a podia sweep or podia simulate output folder")->required();
  render->add_flag("--movie", render_movie, "for a run folder, also write run.mp4");
  render
      ->add_option(
          "--units", render_units,
          "for a run folder: label run.png in model units or in the paper's Table 1 units (asterias: "
          "mm, s, mN; docs/model.md)")
      ->check(CLI::IsMember({"model", "asterias"}));
}

void Commands::add_reproduce(CLI::App& app, const CLI::Validator& threads_check) {
  repro =
      app.add_subcommand("reproduce", "run every case of the paper and write REPORT.md beside its claims");
  repro->add_option("--out", ra.out, "output folder")->required();
  repro->add_flag("--quick", ra.quick, "coarse grids and few runs (seconds)");
  repro->add_flag("--movies", ra.movies,
                  "also the movies of the paper's S1-S9 (the full study only; minutes)");
  repro->add_flag(
      "--sensitivity", ra.sensitivity,
      "also every claim under each open choice of docs/model.md, one at a time (quick studies; minutes)");
  repro->add_option("--threads", ra.threads, "worker threads (default: every core)")->check(threads_check);
  repro
      ->add_option("--units", ra.units,
                   "label the runs' figures in model units or in the paper's Table 1 units (asterias: mm, "
                   "s, mN); the report's numbers stay in model units")
      ->check(CLI::IsMember({"model", "asterias"}));
}

void Commands::add_stand(CLI::App& app) {
  stand = app.add_subcommand(
      "stand", "the standing foot (docs/model.md §7): one vertical foot under weight; trace and cycle times");
  stand->add_option("--out", st.out, "output folder")->required();
  stand->add_option("--mg", st.mg, "weight (default 0.3; the foot rises from l_min only below 0.5)");
  stand->add_option("--gamma", st.gamma, "mu = mg / gamma (default 2)");
  stand->add_option("--fmax", st.fmax, "peak active force (default 2)");
  stand->add_option("--t-end", st.t_end, "end time (default 40)");
  stand->add_option("--dt", st.dt, "RK4 step, events located inside it (default 1e-3)");
}

void Commands::add_keys(CLI::App& app) {
  keys = app.add_subcommand(
      "keys", "list every parameter key: table, type, default, range, unit, whether a sweep may vary it");
  keys->add_flag("--markdown", keys_markdown, "as a Markdown table (docs/keys.md's)");
  measures = app.add_subcommand(
      "measures", "list every column of results.csv and cells.csv: type, unit (model units) and meaning");
  measures->add_flag("--markdown", measures_markdown, "as a Markdown table");
}

void Commands::add_sweep(CLI::App& app, const CLI::Validator& threads_check,
                         const CLI::Validator& chunk_check) {
  sweep = app.add_subcommand(
      "sweep", "integrate a parameter sweep or Monte Carlo study; write results.csv, cells.csv, sweep.json");
  sweep->add_option("config", sw.config, "sweep TOML file")->check(CLI::ExistingFile);
  sweep->add_option("--preset", sw.preset,
                    "a sweep preset: " + podia::presets::joined(podia::presets::sweep_preset_names()));
  sweep->add_option("--set", sw.sets,
                    "table.key=value (TOML value; a bare key means model.key), applied last; repeatable");
  sweep->add_option("--out", sw.out, "output folder (not needed with --dry-run)");
  sweep->add_option("--threads", sw.threads, "worker threads (default: every core)")->check(threads_check);
  sweep->add_option("--chunk", sw.chunk, "runs per chunk handed to a thread")->check(chunk_check);
  sweep->add_option("--isa", sw.isa, "auto, scalar, sse2, avx2, avx512");
  sweep->add_option("--precision", sw.precision, "double or float");
  sweep->add_option("--backend", sw.backend, "cpu, cuda, or auto (cuda when a usable GPU is present)");
  sweep->add_flag("--resume", sw.resume, "skip the runs already written in DIR");
  sweep->add_flag("--quiet", sw.quiet, "print nothing");
  sweep->add_flag("!--no-images", sw.images, "do not draw the images");
  sweep->add_flag("--allow-large", sw.allow_large,
                  "run even when the estimated steps or memory are over the caps");
  sweep->add_flag("--dry-run", sw.dry_run, "resolve and check the sweep, print its size; write nothing");
}

void Commands::add_boundary(CLI::App& app, const CLI::Validator& threads_check,
                            const CLI::Validator& chunk_check) {
  bnd = app.add_subcommand(
      "boundary",
      "find where a cell statistic crosses a level along an axis (stability limits, "
      "crawl/bounce transition) by scan and bisection; write boundary.csv, results.csv, boundary.json");
  bnd->add_option("config", bd.config, "boundary TOML file (a sweep's tables plus [boundary])")
      ->check(CLI::ExistingFile);
  bnd->add_option("--preset", bd.preset,
                  "a boundary preset: " + podia::presets::joined(podia::presets::boundary_preset_names()));
  bnd->add_option("--set", bd.sets,
                  "table.key=value (TOML value; a bare key means model.key), applied last; repeatable");
  bnd->add_option("--out", bd.out, "output folder (not needed with --dry-run)");
  bnd->add_option("--over", bd.over,
                  "a podia sweep folder of the same plane: draw boundary.png over its phase map");
  bnd->add_option("--threads", bd.threads, "worker threads (default: every core)")->check(threads_check);
  bnd->add_option("--chunk", bd.chunk, "runs per chunk handed to a thread")->check(chunk_check);
  bnd->add_option("--isa", bd.isa, "auto, scalar, sse2, avx2, avx512");
  bnd->add_option("--precision", bd.precision, "double or float");
  bnd->add_option("--backend", bd.backend, "cpu, cuda, or auto");
  bnd->add_flag("--resume", bd.resume, "reuse the runs already in DIR's checkpoint");
  bnd->add_flag("--quiet", bd.quiet, "print nothing");
  bnd->add_flag("!--no-images", bd.images, "do not draw boundary.png");
  bnd->add_flag("--allow-large", bd.allow_large,
                "run even when the estimated steps or memory are over the caps");
  bnd->add_flag("--dry-run", bd.dry_run, "resolve and check the search, print its size; write nothing");
}

void Commands::add_converge(CLI::App& app) {
  conv = app.add_subcommand(
      "converge",
      "run a simulate preset at a ladder of dt against a fine reference: errors, observed orders, the dt for "
      "a tolerance; write convergence.csv, convergence.json, convergence.png");
  conv->add_option("--preset", cv.preset,
                   "a run preset: " + podia::presets::joined(podia::presets::run_preset_names()))
      ->required();
  conv->add_option("--set", cv.sets, "key=value (TOML value), applied last; repeatable");
  conv->add_option("--out", cv.out, "output folder (without it: print the table only)");
  conv->add_option("--tol", cv.tol, "max error in x and y to find a dt for (default 1e-3)");
  conv_dts = conv->add_option(
      "--dts", cv.dts,
      "the ladder, comma-separated (default 0.04,0.02,0.01,0.005,0.0025; reference: a quarter of "
      "the finest)");
  conv->add_flag("!--no-images", cv.images, "do not draw convergence.png");
  conv->add_flag("--allow-large", cv.allow_large, "run even when the estimated steps are over the cap");
}

/// `podia render DIR`: the images of a boundary, sweep or run folder, redrawn from its files.
int render_folder(const std::string& render_dir, bool render_movie, const std::string& render_units) {
#if PODIA_HAVE_RENDER
  namespace fs = std::filesystem;
  if (!fs::is_directory(render_dir)) throw ConfigError("render: '" + render_dir + "' is not a folder");
  const podia::io::FolderLock lock(render_dir);  // not while a sweep or run is writing there
  if (!lock.locked())
    throw ConfigError("render: another podia is writing into '" + render_dir + "'; wait for it");
  podia::io::remove_stale_temporaries(render_dir);
  std::vector<std::string> made;
  if (fs::exists(fs::path(render_dir) / "boundary.csv"))
    made = podia::render::render_boundary_dir(render_dir);
  else if (fs::exists(fs::path(render_dir) / "results.csv"))
    made = podia::render::render_sweep_dir(render_dir);
  else if (fs::exists(fs::path(render_dir) / "trajectory.csv"))
    made = podia::render::render_run_dir(render_dir, render_movie, 2000, render_units);
  else
    throw ConfigError("render: '" + render_dir +
                      "' holds neither a sweep (results.csv) nor a run (trajectory.csv)");
  for (const auto& f : made) std::printf("%s\n", f.c_str());
  return 0;
#else
  (void)render_dir, (void)render_movie, (void)render_units;
  throw ConfigError("render: this build has no render/ (OpenCV)");
#endif
}

int Commands::dispatch() {
  if (*keys) {
    std::fputs((keys_markdown ? podia::keys::format_markdown() : podia::keys::format_text()).c_str(), stdout);
    return 0;
  }
  if (*measures) {
    std::fputs((measures_markdown ? podia::driver::format_measures_markdown()
                                  : podia::driver::format_measures_text())
                   .c_str(),
               stdout);
    return 0;
  }
  if (*sim) return podia::run_simulate(sa);
  if (*conv) {
    cv.dts_given = conv_dts->count() > 0;  // an empty --dts "" is refused, not the default
    return podia::run_converge(cv);
  }
  if (*repro) return podia::run_reproduce(ra);
  if (*stand) return podia::run_stand(st);
  if (*render) return render_folder(render_dir, render_movie, render_units);
  if (*bnd) {
    if (bd.config.empty() == bd.preset.empty())
      throw ConfigError("boundary: give a CONFIG.toml or --preset NAME (one of them)");
    return podia::run_boundary(bd);
  }
  if (*sweep) {
    if (sw.config.empty() == sw.preset.empty())
      throw ConfigError("sweep: give a CONFIG.toml or --preset NAME (one of them)");
    return podia::run_sweep(sw);
  }
  return 0;
}

/// A parse error as one line (a mistyped command named as such, with the nearest command);
/// help and version print as CLI11 prints them. Returns the exit code.
int parse_failed(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (dynamic_cast<const CLI::CallForHelp*>(&e) || dynamic_cast<const CLI::CallForAllHelp*>(&e) ||
      dynamic_cast<const CLI::CallForVersion*>(&e))
    return app.exit(e);
  // a first word that is no option and no command is a mistyped command: say so
  std::vector<std::string_view> commands;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
    commands.push_back(c->get_name());
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(commands.begin(), commands.end(), std::string_view(argv[1])) == commands.end()) {
    print_error(("unknown command '" + podia::io::printable(argv[1]) + "'" +
                 podia::keys::did_you_mean(argv[1], commands) + " (podia --help lists the commands)")
                    .c_str());
    return 2;
  }
  print_error((std::string(e.what()) + " (podia --help lists the options)").c_str());
  return 2;
}

}  // namespace

int podia_main(int argc, char** argv) {
  CLI::App app{"podia: ensemble simulator of sea-star locomotion (Heydari et al.)"};
  app.set_version_flag("--version", PODIA_VERSION);
  app.require_subcommand(1);
  Commands c;
  c.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parse_failed(app, e, argc, argv);
  }
  // only sweeps are spread over MPI ranks: the other ranks leave everything else to rank 0
  if (!*c.sweep && !*c.bnd && !podia::Distributed::world().root()) return 0;
  try {
    return c.dispatch();
  } catch (const ConfigError& e) {
    print_error(e.what());
    return 2;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
}
