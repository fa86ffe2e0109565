#include "render/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "render/grid_map.hpp"
#include "render/plot.hpp"
#include "render/sweep.hpp"
#include "render/table.hpp"

namespace podia::render {
namespace fs = std::filesystem;
namespace {

struct Curve {
  std::vector<double> x, est, lo, hi;
};

/// Fractional index of v among ascending values (linear between neighbours; clamped).
double frac_index(const std::vector<double>& vals, double v) {
  if (vals.size() < 2) return 0;
  if (v <= vals.front()) return (v - vals.front()) / (vals[1] - vals[0]);
  for (std::size_t i = 1; i < vals.size(); ++i)
    if (v <= vals[i]) return double(i - 1) + (v - vals[i - 1]) / (vals[i] - vals[i - 1]);
  const std::size_t n = vals.size();
  return double(n - 1) + (v - vals[n - 1]) / (vals[n - 1] - vals[n - 2]);
}

const std::vector<std::pair<std::string, cv::Scalar>>& kinds() {
  static const std::vector<std::pair<std::string, cv::Scalar>> k = {
      {"lower", {200, 90, 20}},       {"upper", {30, 30, 210}},
      {"transition", {20, 150, 250}}, {"transition_back", {160, 60, 160}},
      {"rise", {200, 90, 20}},        {"fall", {30, 30, 210}}};
  return k;
}

}  // namespace

std::vector<std::string> render_boundary_dir(const std::string& dir, const std::string& over) {
  const fs::path d(dir);
  const nlohmann::json j = read_json((d / "boundary.json").string());
  const std::string outer = j["boundary"].value("outer", ""), inner = j["boundary"].value("inner", "");
  if (outer.empty()) return {};  // one column: nothing to draw against
  const Table t = Table::read((d / "boundary.csv").string());
  const auto ov = t.numbers(outer), est = t.numbers("estimate"), lo = t.numbers("interval_lo"),
             hi = t.numbers("interval_hi");
  const auto& kind = t.text("kind");
  // per kind, the first crossing of each column (as the fits take them)
  std::map<std::string, Curve> curves;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (!std::isfinite(est[r])) continue;
    Curve& c = curves[kind[r]];
    if (!c.x.empty() && c.x.back() == ov[r]) continue;
    c.x.push_back(ov[r]), c.est.push_back(est[r]), c.lo.push_back(lo[r]), c.hi.push_back(hi[r]);
  }
  std::vector<LegendItem> legend;
  for (const auto& [k, col] : kinds())
    if (curves.count(k)) legend.push_back({k + " (band: interval)", col});
  const std::string title = "Boundaries in (" + axis_symbol(outer) + ", " + axis_symbol(inner) +
                            "): " + j["boundary"].value("measure", "") + " at level " +
                            fmt_num(j["boundary"].value("level", 0.5)) + ", resolution " +
                            fmt_num(j["boundary"].value("resolution", 0.0));
  cv::Mat img;
  if (!over.empty()) {
    // over the sweep's phase map: data -> pixels through its cells' centres
    const Sweep s = read_sweep(over);
    if (s.axes.size() != 2 || s.axes[0].name != outer || s.axes[1].name != inner)
      throw std::runtime_error(over + "/sweep.json: not a (" + outer + ", " + inner + ") grid");
    GridMapSpec spec = grid_map_spec(s, GridQuantity::p);
    spec.title = title;
    const GridLayout Lg = layout_grid_map(spec);
    img = draw_grid_map(spec);
    auto px = [&](double x) { return Lg.plot.x + (frac_index(s.axes[0].values, x) + 0.5) * Lg.cw; };
    auto py = [&](double y) {
      return Lg.plot.y + (double(Lg.ny) - 1 - frac_index(s.axes[1].values, y) + 0.5) * Lg.ch;
    };
    cv::Mat layer = img.clone();
    for (const auto& [k, col] : kinds()) {
      if (!curves.count(k)) continue;
      const Curve& c = curves[k];
      std::vector<cv::Point> poly;
      for (std::size_t i = 0; i < c.x.size(); ++i) poly.push_back({int(px(c.x[i])), int(py(c.hi[i]))});
      for (std::size_t i = c.x.size(); i-- > 0;) poly.push_back({int(px(c.x[i])), int(py(c.lo[i]))});
      cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, col);
    }
    cv::addWeighted(layer, 0.35, img, 0.65, 0, img);
    cv::Mat clip = img(Lg.plot);
    for (const auto& [k, col] : kinds()) {
      if (!curves.count(k)) continue;
      const Curve& c = curves[k];
      for (std::size_t i = 1; i < c.x.size(); ++i)
        cv::line(clip, {int(px(c.x[i - 1])) - Lg.plot.x, int(py(c.est[i - 1])) - Lg.plot.y},
                 {int(px(c.x[i])) - Lg.plot.x, int(py(c.est[i])) - Lg.plot.y}, col, 2, cv::LINE_AA);
    }
    // the curves' key under the map's own legend, in as many rows as the width needs
    std::vector<std::vector<LegendItem>> rows(1);
    int w = 0;
    for (const auto& it : legend) {
      const int iw = 22 + 6 + text_box(it.label, kTickScale).width + 24;
      if (w + iw > img.cols - 16 && !rows.back().empty()) rows.emplace_back(), w = 0;
      rows.back().push_back(it);
      w += iw;
    }
    const int row_h = text_box("Ag", kTickScale).height + 10, y0 = img.rows + 4;
    cv::copyMakeBorder(img, img, 0, int(rows.size()) * row_h + 8, 0, 0, cv::BORDER_CONSTANT, kWhite);
    for (std::size_t k = 0; k < rows.size(); ++k) draw_legend_row(img, y0 + int(k) * row_h, rows[k]);
  } else {
    const PanelLayout L = panel_layout(1, 1, {760, 460}, 2);
    img = cv::Mat(L.image, CV_8UC3, kWhite);
    draw_title(img, wrap_text(title, ", ", kTitleScale, L.image.width - 20));
    std::vector<double> xs, ys;
    for (const auto& [k, c] : curves) {
      xs.insert(xs.end(), c.x.begin(), c.x.end());
      ys.insert(ys.end(), c.lo.begin(), c.lo.end());
      ys.insert(ys.end(), c.hi.begin(), c.hi.end());
    }
    const cv::Vec2d xr = auto_range(xs, 0.03), yr = auto_range(ys, 0.06);
    Axes ax{L.plots[0], xr[0], xr[1], yr[0], yr[1]};
    ax.xpi = is_angle_axis(outer);
    ax.ypi = is_angle_axis(inner);
    draw_axes(img, ax, axis_symbol(outer), axis_symbol(inner), "boundary estimates and their intervals");
    for (const auto& [k, col] : kinds()) {
      if (!curves.count(k)) continue;
      const Curve& c = curves[k];
      fill_band(img, ax, c.x, c.lo, c.hi, col, 0.25);
      plot_line(img, ax, c.x, c.est, col, 2);
    }
    draw_legend(img, ax, legend, 0);
  }
  const std::string path = (d / "boundary.png").string();
  save_png(img, path);
  return {path};
}

}  // namespace podia::render
