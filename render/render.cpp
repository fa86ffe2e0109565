#include "render/render.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include "render/grid_map.hpp"
#include "render/movie.hpp"
#include "render/plot.hpp"
#include "render/run_figure.hpp"
#include "render/sweep_figures.hpp"

namespace podia::render {

namespace fs = std::filesystem;

std::vector<std::string> render_sweep_dir(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": not a directory");
  const Sweep s = read_sweep(dir);
  // every figure is drawn before the first is saved: a table that cannot be drawn (a damaged
  // cells.csv) fails the command with the folder as it was, not with some images redrawn
  std::vector<std::pair<cv::Mat, const char*>> figures;
  auto save = [&](cv::Mat img, const char* name) { figures.emplace_back(std::move(img), name); };
  if (s.kind == "montecarlo") {
    save(robustness_figure(s), "robustness.png");
  } else if (s.kind == "grid") {
    if (s.axes.size() == 2) {
      if (!s.cells) throw std::runtime_error((fs::path(dir) / "cells.csv").string() + ": missing");
      // (cost of transport is the cost of locomotion times the metric window's length: the same
      // map, so it is not drawn; GridQuantity::cost_transport still draws it on request)
      for (GridQuantity q : {GridQuantity::p, GridQuantity::bounce, GridQuantity::cost_locomotion})
        save(draw_grid_map(grid_map_spec(s, q)), grid_map_file(q));
      save(gait_map(s), "phase_gait.png");  // the categorical gait map, as the paper's Fig. 10
      save(fail_map(s), "phase_fail.png");
    } else if (s.axes.size() == 1) {
      save(line_sweep_figure(s), "sweep_1d.png");
    }
  } else {
    throw std::runtime_error((fs::path(dir) / "sweep.json").string() + ": unknown kind '" + s.kind + "'");
  }
  std::vector<std::string> out;
  for (const auto& [img, name] : figures) {
    const std::string path = (fs::path(dir) / name).string();
    save_png(img, path);
    out.push_back(path);
  }
  return out;
}

std::vector<std::string> render_run_dir(const std::string& dir, bool movie, int max_frames,
                                        const std::string& units) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": not a directory");
  const RunData r = read_run(dir);
  const Units u = units_for(units, r);
  std::vector<std::string> out;
  const std::string png = (fs::path(dir) / "run.png").string();
  save_png(run_figure(r, u), png);
  out.push_back(png);
  if (movie) {
    MovieOptions o;
    o.max_frames = max_frames;
    out.push_back(write_movie(r, o));
  }
  return out;
}

}  // namespace podia::render
