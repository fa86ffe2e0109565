#pragma once
/// A small plotting kit over OpenCV: text placement (Hershey fonts, incl. rotated labels),
/// "nice" ticks, data-to-pixel axes, lines / dots / bands clipped to the plot, viridis.
/// Sizes are in pixels at 100%; fonts are fixed so they stay legible however big a figure is.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace podia::render {

inline constexpr int kFont = 2;  // cv::FONT_HERSHEY_DUPLEX
inline constexpr double kTickScale = 0.45;
inline constexpr double kLabelScale = 0.52;
inline constexpr double kTitleScale = 0.6;

inline const cv::Scalar kBlack{0, 0, 0};
inline const cv::Scalar kWhite{255, 255, 255};
inline const cv::Scalar kGridGrey{228, 228, 228};

/// Text markup, understood by every function here that takes text: a span between two '$' is
/// math, in which the names alpha beta gamma Delta theta phi lambda mu pi pm times (whole words)
/// are drawn as Greek letters / signs (the Hershey fonts have none), "_x" or "_{xy}" is a
/// subscript (smaller, lowered), "^{xy}" a superscript. "$F_{max}$" is F with subscript max.
/// The same text with the markup spelled out plainly ("F_max"), e.g. for a test.
std::string plain_text(const std::string& s);
/// Box of `s` at `scale`: width, and height including the part below the baseline.
cv::Size text_box(const std::string& s, double scale);
/// Draws `s` with its box aligned to `at`: ha -1/0/+1 = left/centre/right, va -1/0/+1 = top/middle/bottom.
void draw_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int ha, int va,
               const cv::Scalar& color = kBlack);
/// Draws `s` turned 90 degrees counter-clockwise (reads bottom to top), centred on `centre`.
/// Composited by darkening, so meant for light backgrounds.
void draw_text_up(cv::Mat& img, const std::string& s, cv::Point centre, double scale,
                  const cv::Scalar& color = kBlack);
/// Splits `s` at `sep` into lines no wider than `width` pixels (a piece wider than that stays whole).
std::vector<std::string> wrap_text(const std::string& s, const std::string& sep, double scale, int width);

/// Short text for a number: up to `sig` significant digits, no trailing zeros, "-0" shown as "0".
std::string fmt_num(double v, int sig = 4);
/// Ticks at 1, 2 or 5 times a power of ten inside [lo, hi], at most about `max_count` of them.
std::vector<double> nice_ticks(double lo, double hi, int max_count);
/// Ticks at multiples of pi/36, pi/24, pi/12, pi/6, pi/4, pi/3, pi/2, pi, 2 pi, ... (an angle axis).
std::vector<double> pi_ticks(double lo, double hi, int max_count);
/// A multiple of pi/72 as a reduced fraction in markup ("$pi/6$", "$2pi/3$", "-$pi$", "0"); else fmt_num.
std::string pi_label(double v);
/// The label of tick value v: pi_label on an angle axis, else fmt_num.
std::string tick_label(double v, bool pi);
/// The axis label of a model / perturbation key as the paper writes it (markup): fmax -> "$F_{max}$",
/// gamma -> "$gamma$", mg -> "$mg$", dtheta -> "$Delta theta$ (rad)", ...; other names unchanged.
std::string axis_symbol(const std::string& name);
/// Whether the key is an angle in radians (its ticks are pi fractions).
bool is_angle_axis(const std::string& name);
/// [min, max] of the finite values, padded by `pad` of the span; a safe range when all equal or none finite.
cv::Vec2d auto_range(const std::vector<double>& v, double pad = 0.05);
cv::Vec2d merge_range(cv::Vec2d a, cv::Vec2d b);

/// Viridis colour (BGR) for u in [0, 1] (clamped): index round(255 u) into OpenCV's COLORMAP_VIRIDIS.
cv::Vec3b viridis(double u);
/// The 256-entry viridis table, BGR.
const std::vector<cv::Vec3b>& viridis_table();
/// Index of the viridis entry nearest to `c` (squared BGR distance).
int viridis_index(const cv::Vec3b& c);
/// A distinct line colour for series k of n: tab10 for n <= 10, a hue sweep beyond.
cv::Scalar series_color(int k, int n);
/// Colour k (mod 10) of the qualitative tab10 palette, BGR.
cv::Scalar tab10(int k);

/// A plot area: data ranges mapped onto pixel rectangle `r` (y up).
struct Axes {
  cv::Rect r;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  bool xpi = false, ypi = false;  // angle axes: ticks at pi fractions
  bool xtick_labels = true;       // false: x tick marks and grid only (another axis below labels them)
  double px(double x) const { return r.x + (x - x0) / (x1 - x0) * r.width; }
  double py(double y) const { return r.y + r.height - (y - y0) / (y1 - y0) * r.height; }
};

/// Frame, grid lines, ticks with labels, axis labels and a panel title above the frame.
/// Ticks are chosen from the ranges unless given.
void draw_axes(cv::Mat& img, const Axes& ax, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, std::vector<double> xticks = {}, std::vector<double> yticks = {});
/// Polyline through the points, broken at NaN, clipped to the plot.
void plot_line(cv::Mat& img, const Axes& ax, const std::vector<double>& x, const std::vector<double>& y,
               const cv::Scalar& color, int thickness = 1);
/// Filled dots.
void plot_dots(cv::Mat& img, const Axes& ax, const std::vector<double>& x, const std::vector<double>& y,
               const cv::Scalar& color, int radius = 2);
/// Band between lo(x) and hi(x), blended with `alpha` (NaN points split the band).
void fill_band(cv::Mat& img, const Axes& ax, const std::vector<double>& x, const std::vector<double>& lo,
               const std::vector<double>& hi, const cv::Scalar& color, double alpha);
/// A legend box in the plot's top-right (corner = 1) or top-left (corner = 0) corner.
struct LegendItem {
  std::string label;
  cv::Scalar color;
  bool dot = false;  // a dot instead of a line sample
};
void draw_legend(cv::Mat& img, const Axes& ax, const std::vector<LegendItem>& items, int corner = 1);
/// The same items in one centred row whose top is at `y` (a figure-wide key, off the data).
void draw_legend_row(cv::Mat& img, int y, const std::vector<LegendItem>& items);

/// Panels on a grid: each panel a `plot` sized plot area with room around it for labels;
/// the figure title (wrapped) on top. Returns the axes rectangles, row by row.
struct PanelLayout {
  cv::Size image;
  std::vector<cv::Rect> plots;
  int title_height = 0;
};
PanelLayout panel_layout(int panels, int cols, cv::Size plot, int title_lines);
/// Draws the (already wrapped) title lines centred at the top.
void draw_title(cv::Mat& img, const std::vector<std::string>& lines);

/// Encodes PNG to "path.tmp", then renames it to `path`; throws on failure.
void save_png(const cv::Mat& img, const std::string& path);

}  // namespace podia::render
