#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/io.hpp"

namespace podia::render {

namespace {
constexpr int kShift = 3;  // sub-pixel bits for anti-aliased drawing
constexpr double kOne = 1 << kShift;
cv::Point sub(double x, double y) { return {int(std::lround(x * kOne)), int(std::lround(y * kOne))}; }
}  // namespace

cv::Size text_box(const std::string& s, double scale) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  return {sz.width, sz.height + base};
}

void draw_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int ha, int va,
               const cv::Scalar& color) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  int x = at.x - (ha < 0 ? 0 : ha == 0 ? sz.width / 2 : sz.width);
  const int total = sz.height + base;
  int top = at.y - (va < 0 ? 0 : va == 0 ? total / 2 : total);
  cv::putText(img, s, {x, top + sz.height}, kFont, scale, color, 1, cv::LINE_AA);
}

void draw_text_up(cv::Mat& img, const std::string& s, cv::Point centre, double scale,
                  const cv::Scalar& color) {
  const cv::Size box = text_box(s, scale);
  cv::Mat tile(box.height + 4, box.width + 4, img.type(), kWhite);
  draw_text(tile, s, {2, 2}, scale, -1, -1, color);
  cv::rotate(tile, tile, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - tile.cols / 2, centre.y - tile.rows / 2, tile.cols, tile.rows);
  const cv::Rect clip = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clip.empty()) return;
  cv::Mat roi = img(clip);
  cv::min(roi, tile(cv::Rect(clip.x - dst.x, clip.y - dst.y, clip.width, clip.height)), roi);
}

std::vector<std::string> wrap_text(const std::string& s, const std::string& sep, double scale, int width) {
  std::vector<std::string> pieces;
  std::size_t start = 0;
  for (;;) {
    const std::size_t k = s.find(sep, start);
    if (k == std::string::npos) {
      pieces.push_back(s.substr(start));
      break;
    }
    pieces.push_back(s.substr(start, k - start));
    start = k + sep.size();
  }
  std::vector<std::string> lines;
  std::string cur;
  for (const auto& p : pieces) {
    const std::string trial = cur.empty() ? p : cur + sep + p;
    if (!cur.empty() && text_box(trial, scale).width > width) {
      lines.push_back(cur);
      cur = p;
    } else {
      cur = trial;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string fmt_num(double v, int sig) {
  if (std::isnan(v)) return "nan";
  if (std::abs(v) < 1e-12) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", sig, v);
  return buf;
}

std::vector<double> nice_ticks(double lo, double hi, int max_count) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, max_count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) t.push_back(k * step);
  return t;
}

cv::Vec2d auto_range(const std::vector<double>& v, double pad) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double h = std::max(0.5 * std::abs(hi), 0.5);
    return {lo - h, hi + h};
  }
  const double p = pad * (hi - lo);
  return {lo - p, hi + p};
}

cv::Vec2d merge_range(cv::Vec2d a, cv::Vec2d b) { return {std::min(a[0], b[0]), std::max(a[1], b[1])}; }

const std::vector<cv::Vec3b>& viridis_table() {
  static const std::vector<cv::Vec3b> table = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<uchar>(0, i) = uchar(i);
    cv::Mat colored;
    cv::applyColorMap(ramp, colored, cv::COLORMAP_VIRIDIS);
    std::vector<cv::Vec3b> t(256);
    for (int i = 0; i < 256; ++i) t[i] = colored.at<cv::Vec3b>(0, i);
    return t;
  }();
  return table;
}

cv::Vec3b viridis(double u) {
  if (std::isnan(u)) u = 0;
  const int i = int(std::lround(std::clamp(u, 0.0, 1.0) * 255.0));
  return viridis_table()[std::size_t(i)];
}

int viridis_index(const cv::Vec3b& c) {
  const auto& t = viridis_table();
  int best = 0, best_d = 1 << 30;
  for (int i = 0; i < 256; ++i) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d += (int(t[i][k]) - int(c[k])) * (int(t[i][k]) - int(c[k]));
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

cv::Scalar series_color(int k, int n) {
  // Hue around the wheel at fixed, fairly dark lightness: distinct for ~12 series, a smooth
  // sweep beyond that (neighbouring feet get neighbouring hues).
  const double h = n <= 1 ? 0.0 : 300.0 * k / std::max(1, n - 1);  // red .. magenta, never wraps
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h / 2.0, 220, 200)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

void draw_axes(cv::Mat& img, const Axes& ax, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, std::vector<double> xticks, std::vector<double> yticks) {
  const cv::Rect r = ax.r;
  if (xticks.empty()) xticks = nice_ticks(ax.x0, ax.x1, std::max(2, r.width / 90));
  if (yticks.empty()) yticks = nice_ticks(ax.y0, ax.y1, std::max(2, r.height / 45));
  // grid first, frame on top
  for (double t : xticks) {
    const int x = int(std::lround(ax.px(t)));
    if (x > r.x && x < r.x + r.width) cv::line(img, {x, r.y + 1}, {x, r.y + r.height - 1}, kGridGrey, 1);
  }
  for (double t : yticks) {
    const int y = int(std::lround(ax.py(t)));
    if (y > r.y && y < r.y + r.height) cv::line(img, {r.x + 1, y}, {r.x + r.width - 1, y}, kGridGrey, 1);
  }
  cv::rectangle(img, r, kBlack, 1);
  const int tick = 4;
  int lab_h = 0;
  for (double t : xticks) {
    const int x = int(std::lround(ax.px(t)));
    if (x < r.x - 1 || x > r.x + r.width + 1) continue;
    cv::line(img, {x, r.y + r.height}, {x, r.y + r.height + tick}, kBlack, 1);
    const std::string s = fmt_num(t);
    draw_text(img, s, {x, r.y + r.height + tick + 3}, kTickScale, 0, -1);
    lab_h = std::max(lab_h, text_box(s, kTickScale).height);
  }
  int lab_w = 0;
  for (double t : yticks) {
    const int y = int(std::lround(ax.py(t)));
    if (y < r.y - 1 || y > r.y + r.height + 1) continue;
    cv::line(img, {r.x - tick, y}, {r.x, y}, kBlack, 1);
    const std::string s = fmt_num(t);
    draw_text(img, s, {r.x - tick - 3, y}, kTickScale, 1, 0);
    lab_w = std::max(lab_w, text_box(s, kTickScale).width);
  }
  if (!xlabel.empty())
    draw_text(img, xlabel, {r.x + r.width / 2, r.y + r.height + tick + 3 + lab_h + 5}, kLabelScale, 0, -1);
  if (!ylabel.empty()) {
    const int h = text_box(ylabel, kLabelScale).height;
    draw_text_up(img, ylabel, {r.x - tick - 3 - lab_w - 6 - h / 2, r.y + r.height / 2}, kLabelScale);
  }
  if (!title.empty()) draw_text(img, title, {r.x + r.width / 2, r.y - 6}, kLabelScale, 0, 1);
}

void plot_line(cv::Mat& img, const Axes& ax, const std::vector<double>& x, const std::vector<double>& y,
               const cv::Scalar& color, int thickness) {
  cv::Mat roi = img(ax.r);  // drawing in the sub-image clips to the plot
  std::vector<cv::Point> run;
  auto flush = [&] {
    if (run.size() >= 2) cv::polylines(roi, run, false, color, thickness, cv::LINE_AA, kShift);
    run.clear();
  };
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      flush();
      continue;
    }
    // keep far-off points bounded so the fixed-point coordinates cannot overflow
    const double px = std::clamp(ax.px(x[i]) - ax.r.x, -1e5, 1e5),
                 py = std::clamp(ax.py(y[i]) - ax.r.y, -1e5, 1e5);
    run.push_back(sub(px, py));
  }
  flush();
}

void plot_dots(cv::Mat& img, const Axes& ax, const std::vector<double>& x, const std::vector<double>& y,
               const cv::Scalar& color, int radius) {
  cv::Mat roi = img(ax.r);
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double px = ax.px(x[i]) - ax.r.x, py = ax.py(y[i]) - ax.r.y;
    if (px < -10 || py < -10 || px > ax.r.width + 10 || py > ax.r.height + 10) continue;
    cv::circle(roi, sub(px, py), radius * int(kOne), color, cv::FILLED, cv::LINE_AA, kShift);
  }
}

void fill_band(cv::Mat& img, const Axes& ax, const std::vector<double>& x, const std::vector<double>& lo,
               const std::vector<double>& hi, const cv::Scalar& color, double alpha) {
  cv::Mat roi = img(ax.r);
  cv::Mat layer = roi.clone();
  std::vector<cv::Point> top, bottom;
  auto flush = [&] {
    if (top.size() >= 2) {
      std::vector<cv::Point> poly(top);
      poly.insert(poly.end(), bottom.rbegin(), bottom.rend());
      cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, color, cv::LINE_AA, kShift);
    }
    top.clear();
    bottom.clear();
  };
  const std::size_t n = std::min({x.size(), lo.size(), hi.size()});
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(lo[i]) || !std::isfinite(hi[i])) {
      flush();
      continue;
    }
    const double px = ax.px(x[i]) - ax.r.x;
    top.push_back(sub(px, std::clamp(ax.py(hi[i]) - ax.r.y, -1e5, 1e5)));
    bottom.push_back(sub(px, std::clamp(ax.py(lo[i]) - ax.r.y, -1e5, 1e5)));
  }
  flush();
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

void draw_legend(cv::Mat& img, const Axes& ax, const std::vector<LegendItem>& items, int corner) {
  if (items.empty()) return;
  int w = 0, h = 0;
  for (const auto& it : items) {
    const cv::Size b = text_box(it.label, kTickScale);
    w = std::max(w, b.width);
    h = std::max(h, b.height);
  }
  const int row = h + 6, sample = 22, pad = 6;
  const int bw = pad + sample + 6 + w + pad, bh = pad + row * int(items.size()) + pad - 6;
  const int x0 = corner == 1 ? ax.r.x + ax.r.width - bw - 6 : ax.r.x + 6, y0 = ax.r.y + 6;
  cv::Mat roi = img(cv::Rect(x0, y0, bw, bh) & cv::Rect(0, 0, img.cols, img.rows));
  cv::Mat white(roi.size(), roi.type(), kWhite);
  cv::addWeighted(white, 0.85, roi, 0.15, 0.0, roi);
  cv::rectangle(img, cv::Rect(x0, y0, bw, bh), cv::Scalar(160, 160, 160), 1);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int yc = y0 + pad + int(i) * row + h / 2;
    if (items[i].dot)
      cv::circle(img, {x0 + pad + sample / 2, yc}, 3, items[i].color, cv::FILLED, cv::LINE_AA);
    else
      cv::line(img, {x0 + pad, yc}, {x0 + pad + sample, yc}, items[i].color, 2, cv::LINE_AA);
    draw_text(img, items[i].label, {x0 + pad + sample + 6, yc}, kTickScale, -1, 0);
  }
}

void draw_legend_row(cv::Mat& img, int y, const std::vector<LegendItem>& items) {
  const int sample = 22, gap = 24;
  int w = 0;
  for (const auto& it : items) w += sample + 6 + text_box(it.label, kTickScale).width + gap;
  int x = std::max(4, (img.cols - w + gap) / 2);
  const int yc = y + text_box("Ag", kTickScale).height / 2;
  for (const auto& it : items) {
    if (it.dot)
      cv::circle(img, {x + sample / 2, yc}, 3, it.color, cv::FILLED, cv::LINE_AA);
    else if (it.label.find("std") != std::string::npos)  // a band: a filled swatch
      cv::rectangle(img, cv::Rect(x, yc - 5, sample, 10), it.color, cv::FILLED);
    else
      cv::line(img, {x, yc}, {x + sample, yc}, it.color, 2, cv::LINE_AA);
    draw_text(img, it.label, {x + sample + 6, yc}, kTickScale, -1, 0);
    x += sample + 6 + text_box(it.label, kTickScale).width + gap;
  }
}

PanelLayout panel_layout(int panels, int cols, cv::Size plot, int title_lines) {
  cols = std::max(1, std::min(cols, panels));
  const int rows = (panels + cols - 1) / cols;
  const int left = 86, right = 24, top = 34, bottom = 52;  // room for tick labels, axis labels, panel title
  const int line_h = text_box("Ag", kTitleScale).height + 8;
  PanelLayout L;
  L.title_height = title_lines > 0 ? 10 + title_lines * line_h : 0;
  const int cell_w = left + plot.width + right, cell_h = top + plot.height + bottom;
  L.image = {cols * cell_w + 10, L.title_height + rows * cell_h + 6};
  for (int i = 0; i < panels; ++i) {
    const int r = i / cols, c = i % cols;
    L.plots.emplace_back(5 + c * cell_w + left, L.title_height + r * cell_h + top, plot.width, plot.height);
  }
  return L;
}

void draw_title(cv::Mat& img, const std::vector<std::string>& lines) {
  const int line_h = text_box("Ag", kTitleScale).height + 8;
  for (std::size_t i = 0; i < lines.size(); ++i)
    draw_text(img, lines[i], {img.cols / 2, 10 + int(i) * line_h}, kTitleScale, 0, -1);
}

void save_png(const cv::Mat& img, const std::string& path) {
  // encoded in memory, then written through podia::io: every write checked, the PNG appears
  // whole or not at all, and no temporary survives a failure
  std::vector<uchar> buf;
  if (!cv::imencode(".png", img, buf)) throw std::runtime_error(path + ": PNG encoding failed");
  io::write_atomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace podia::render
