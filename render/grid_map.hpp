#pragma once
/// A cell map over a two-axis sweep: one coloured rectangle per cell (viridis over [lo, hi]),
/// failed cells grey with hatching, an optional boundary where a second field crosses a level
/// (drawn along cell edges), a colour bar, tick labels at the cell centres, and a wrapped title.
/// Everything is sized from the grid: cells shrink as the grid grows, fonts do not.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/sweep.hpp"

namespace podia::render {

inline const cv::Vec3b kFailFill{188, 188, 188};   // failed cell (BGR)
inline const cv::Vec3b kFailHatch{112, 112, 112};  // its hatching
inline const cv::Vec3b kNoData{255, 255, 255};     // a cell with no value

struct GridMapSpec {
  std::string title;     // first title line
  std::string subtitle;  // wrapped at ", "
  std::string xname, yname;
  std::vector<double> xv, yv;     // axis values, one per column / row
  bool xpi = false, ypi = false;  // angle axes: ticks at pi fractions
  GridField value;
  double lo = 0, hi = 1;     // colour range
  std::vector<char> failed;  // per cell, same order as value
  GridField contour;         // empty (nx = 0) for none
  double contour_level = 0.5;
  std::string contour_label;  // legend text for the boundary
  std::string bar_label;
  /// A categorical map: each (value, name) a block of the key in place of the colour bar
  /// (the cells' values are these values); empty for a continuous colour bar.
  std::vector<std::pair<double, std::string>> categories;
  std::string fail_label = "fail fraction >= 0.5";  // legend text of the hatched cells
};

struct GridLayout {
  cv::Size image;
  cv::Rect plot;             // the cells
  int cw = 0, ch = 0;        // cell size in pixels
  cv::Rect bar;              // the colour bar itself (bottom = lo, top = hi)
  cv::Rect xticks;           // the band holding the x tick labels
  cv::Rect yticks;           // the band holding the y tick labels
  int xstep = 1, ystep = 1;  // about one tick every xstep-th column, ystep-th row
  /// Ticks: on an evenly spaced axis at round values (1-2-5 steps, or pi fractions), placed
  /// between cell centres by their value; else at every xstep-th cell centre. Position in cells
  /// from the first cell's centre (0 = centre of column / row 0), and the (markup) label.
  std::vector<double> xtick_at, ytick_at;
  std::vector<std::string> xtick_label, ytick_label;
  std::vector<std::string> title;
  int legend_y = 0;
  int nx = 0, ny = 0;
  /// The pixel rectangle of cell (ix, iy); iy = 0 is the bottom row.
  cv::Rect cell(int ix, int iy) const { return {plot.x + ix * cw, plot.y + (ny - 1 - iy) * ch, cw, ch}; }
};

GridLayout layout_grid_map(const GridMapSpec& spec);
cv::Mat draw_grid_map(const GridMapSpec& spec);

/// Which map of a two-axis grid sweep.
enum class GridQuantity { p, bounce, cost_locomotion, cost_transport };
/// The spec render_sweep_dir draws for `q` (the tests use it to find cells and the colour range).
GridMapSpec grid_map_spec(const Sweep& s, GridQuantity q);
/// The two categorical maps of a two-axis grid (render/phase_extras.cpp): each cell's gait
/// (unstable, crawl or bounce) and its failure fraction.
cv::Mat gait_map(const Sweep& s);
cv::Mat fail_map(const Sweep& s);
/// Its file name: phase_p.png, phase_bounce.png, cost_locomotion.png, cost_transport.png.
const char* grid_map_file(GridQuantity q);

}  // namespace podia::render
