#include "render/phase_extras.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "render/grid_map.hpp"
#include "render/plot.hpp"
#include "render/sweep.hpp"

namespace podia::render {

cv::Mat gait_map(const Sweep& s) {
  // the category: 0 unstable, 0.5 crawl, 1 bounce (three well-separated viridis colours)
  GridMapSpec g = grid_map_spec(s, GridQuantity::bounce);
  const GridField fail = grid_field(s, "fail_fraction"), crawl = grid_field(s, "crawl_fraction"),
                  bounce = grid_field(s, "bounce_fraction");
  for (std::size_t i = 0; i < g.value.value.size(); ++i) {
    const double f = fail.value[i], c = crawl.value[i], b = bounce.value[i];
    g.value.value[i] = !std::isfinite(f) ? NAN : f >= 0.5 ? 0.0 : (b > c ? 1.0 : 0.5);
  }
  g.title = "Gait: unstable / crawl / bounce (the majority of a cell's stable runs)";
  g.bar_label = "gait";
  g.categories = {{0.5, "crawl"}, {1.0, "bounce"}};  // unstable: the hatched cells
  g.fail_label = "unstable (fail fraction >= 0.5)";
  g.lo = 0;
  g.hi = 1;
  return draw_grid_map(g);
}

cv::Mat fail_map(const Sweep& s) {
  // the failure fraction, every cell coloured (no grey for failed cells)
  GridMapSpec f = grid_map_spec(s, GridQuantity::bounce);
  f.value = grid_field(s, "fail_fraction");
  f.failed.assign(f.failed.size(), 0);
  f.title = "Fraction of runs that fail";
  f.bar_label = "failure fraction";
  f.lo = 0;
  f.hi = 1;
  return draw_grid_map(f);
}

std::vector<std::string> render_phase_extras(const std::string& dir) {
  namespace fs = std::filesystem;
  const Sweep s = read_sweep(dir);
  if (s.kind != "grid" || s.axes.size() != 2 || !s.cells)
    throw std::runtime_error(dir + ": not a two-axis grid sweep with cells.csv");
  const cv::Mat g = gait_map(s), f = fail_map(s);  // both drawn before either is saved
  const std::string gait = (fs::path(dir) / "phase_gait.png").string(),
                    fails = (fs::path(dir) / "phase_fail.png").string();
  save_png(g, gait);
  save_png(f, fails);
  return {gait, fails};
}

}  // namespace podia::render
