#include "render/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "render/plot.hpp"

namespace podia::render {

namespace {

constexpr int kTick = 4;
constexpr int kBarWidth = 20;

int max_width(const std::vector<std::string>& v) {
  int w = 0;
  for (const auto& s : v) w = std::max(w, text_box(s, kTickScale).width);
  return w;
}

/// Ticks of one axis of `n` cells of `cell` px: `room(labels)` is the px a label needs along the
/// axis. Returns the step in cells (about) and fills positions and labels.
int axis_ticks(const std::vector<double>& v, int cell, bool pi, const std::function<int(int)>& room,
               std::vector<double>& at, std::vector<std::string>& label) {
  const std::size_t n = v.size();
  at.clear();
  label.clear();
  bool even = n >= 3;
  const double d = n >= 2 ? v[1] - v[0] : 0.0;
  for (std::size_t i = 1; even && i < n; ++i)
    even = d != 0 && std::abs((v[i] - v[i - 1]) - d) <= 1e-6 * std::abs(d);
  if (even) {
    for (int count = std::max(2, int(n)); count >= 2; --count) {
      const auto t = pi ? pi_ticks(std::min(v.front(), v.back()), std::max(v.front(), v.back()), count)
                        : nice_ticks(std::min(v.front(), v.back()), std::max(v.front(), v.back()), count);
      std::vector<std::string> lab;
      for (double x : t) lab.push_back(tick_label(x, pi));
      int w = 0;
      for (const auto& l : lab) w = std::max(w, room(text_box(l, kTickScale).width));
      if (t.size() < 2 || double(cell) * std::abs(t[1] - t[0]) / std::abs(d) >= w || count == 2) {
        for (double x : t) at.push_back((x - v.front()) / d);
        label = lab;
        return t.size() >= 2 ? std::max(1, int(std::lround(std::abs(t[1] - t[0]) / std::abs(d)))) : 1;
      }
    }
  }
  // uneven: every step-th cell centre
  int w = 0;
  for (double x : v) w = std::max(w, room(text_box(tick_label(x, pi), kTickScale).width));
  const int step = std::max(1, (w + cell - 1) / std::max(1, cell));
  for (std::size_t i = 0; i < n; i += std::size_t(step)) {
    at.push_back(double(i));
    label.push_back(tick_label(v[i], pi));
  }
  return step;
}

struct Legend {
  std::vector<std::string> labels;
  std::vector<int> kinds;  // 0 hatched swatch, 1 boundary line, 2 no-data swatch
};

Legend legend_of(const GridMapSpec& s) {
  Legend L;
  int failed = 0, nodata = 0;
  for (std::size_t i = 0; i < s.value.value.size(); ++i) {
    if (i < s.failed.size() && s.failed[i])
      ++failed;
    else if (!std::isfinite(s.value.value[i]))
      ++nodata;
  }
  if (failed) L.labels.push_back(s.fail_label), L.kinds.push_back(0);
  if (s.contour.nx > 0) L.labels.push_back(s.contour_label), L.kinds.push_back(1);
  if (nodata) L.labels.push_back("no data"), L.kinds.push_back(2);
  return L;
}

constexpr int kSwatch = 26;

}  // namespace

GridLayout layout_grid_map(const GridMapSpec& s) {
  GridLayout L;
  L.nx = s.value.nx;
  L.ny = s.value.ny;
  if (L.nx <= 0 || L.ny <= 0) throw std::runtime_error("grid map: empty grid");
  // Square cells that fill about 640 x 520 px, never smaller than 2 px or larger than 120 px,
  // stretched along an axis with very few cells so the plot is not a sliver.
  const int c = std::clamp(std::min(640 / L.nx, 520 / L.ny), 2, 120);
  L.cw = std::max(c, std::min(120, 320 / L.nx));
  L.ch = std::max(c, std::min(120, 260 / L.ny));
  const int pw = L.nx * L.cw, ph = L.ny * L.ch;

  const int lab_h = text_box("0123456789", kTickScale).height;
  L.xstep = axis_ticks(
      s.xv, L.cw, s.xpi, [](int w) { return w + 14; }, L.xtick_at, L.xtick_label);
  L.ystep = axis_ticks(
      s.yv, L.ch, s.ypi, [lab_h](int) { return lab_h + 8; }, L.ytick_at, L.ytick_label);
  const int yw = max_width(L.ytick_label);
  const int label_h = text_box("Ag", kLabelScale).height;

  const int left = 14 + label_h + 8 + yw + 3 + kTick;
  std::vector<double> bt = nice_ticks(s.lo, s.hi, std::max(2, ph / 40));
  int bar_w = 0;
  for (double t : bt) bar_w = std::max(bar_w, text_box(fmt_num(t), kTickScale).width);
  for (const auto& c : s.categories) bar_w = std::max(bar_w, text_box(c.second, kTickScale).width);
  const int right = 22 + kBarWidth + kTick + 3 + bar_w + 10 + label_h + 14;

  // Legend items side by side when they fit, else one per row.
  const Legend leg = legend_of(s);
  int leg_w = 0;
  for (const auto& l : leg.labels) leg_w += kSwatch + 6 + text_box(l, kTickScale).width + 20;
  int width = left + pw + right;
  width = std::max(width, std::min(leg_w + 28, 900));
  const int leg_rows = leg.labels.empty() ? 0 : (leg_w + 28 <= width ? 1 : int(leg.labels.size()));

  L.title = {s.title};
  for (auto& line : wrap_text(s.subtitle, ", ", kTitleScale, width - 24))
    if (!line.empty()) L.title.push_back(line);
  // a title word wider than the figure widens the figure
  for (const auto& t : L.title) width = std::max(width, text_box(t, kTitleScale).width + 24);
  const int title_line = text_box("Ag", kTitleScale).height + 8;
  const int top = 12 + int(L.title.size()) * title_line + 10;

  const int extra = (width - (left + pw + right)) / 2;  // centre the plot when the title is wider
  L.plot = {left + extra, top, pw, ph};
  L.yticks = {L.plot.x - kTick - 3 - yw, L.plot.y, yw, ph};
  L.xticks = {L.plot.x, L.plot.y + ph + kTick + 3, pw, lab_h};
  L.bar = {L.plot.x + pw + 22, L.plot.y, kBarWidth, ph};
  const int xlabel_y = L.xticks.y + lab_h + 8;
  L.legend_y = xlabel_y + label_h + 14;
  const int bottom = L.legend_y + leg_rows * (std::max(lab_h, 14) + 10) + 8;
  L.image = {width, bottom};
  return L;
}

cv::Mat draw_grid_map(const GridMapSpec& s) {
  const GridLayout L = layout_grid_map(s);
  cv::Mat img(L.image, CV_8UC3, kWhite);
  draw_title(img, L.title);

  // cells
  const double span = s.hi > s.lo ? s.hi - s.lo : 1.0;
  cv::Mat plot = img(L.plot);
  for (int iy = 0; iy < L.ny; ++iy)
    for (int ix = 0; ix < L.nx; ++ix) {
      const std::size_t i = std::size_t(iy) * std::size_t(L.nx) + std::size_t(ix);
      const double v = s.value.value[i];
      const bool failed = i < s.failed.size() && s.failed[i];
      const cv::Vec3b col = failed ? kFailFill : std::isfinite(v) ? viridis((v - s.lo) / span) : kNoData;
      cv::Rect r = L.cell(ix, iy);
      r.x -= L.plot.x;
      r.y -= L.plot.y;
      plot(r).setTo(cv::Scalar(col[0], col[1], col[2]));
      if (failed)  // 45-degree hatching, continuous across neighbouring failed cells
        for (int y = r.y; y < r.y + r.height; ++y)
          for (int x = r.x; x < r.x + r.width; ++x)
            if ((x + y) % 7 == 0) plot.at<cv::Vec3b>(y, x) = kFailHatch;
    }

  // boundary of {contour >= level} along cell edges: outline dark, then white on top
  if (s.contour.nx == L.nx && s.contour.ny == L.ny) {
    std::vector<std::pair<cv::Point, cv::Point>> segs;
    auto above = [&](int ix, int iy) { return s.contour.at(ix, iy) >= s.contour_level; };
    auto known = [&](int ix, int iy) { return std::isfinite(s.contour.at(ix, iy)); };
    for (int iy = 0; iy < L.ny; ++iy)
      for (int ix = 0; ix < L.nx; ++ix) {
        if (!known(ix, iy)) continue;
        const cv::Rect r = L.cell(ix, iy);
        if (ix + 1 < L.nx && known(ix + 1, iy) && above(ix, iy) != above(ix + 1, iy))
          segs.push_back({{r.x + r.width, r.y}, {r.x + r.width, r.y + r.height}});
        if (iy + 1 < L.ny && known(ix, iy + 1) && above(ix, iy) != above(ix, iy + 1))
          segs.push_back({{r.x, r.y}, {r.x + r.width, r.y}});
      }
    const int t = std::clamp(std::min(L.cw, L.ch) / 8, 1, 3);
    for (const auto& [a, b] : segs) cv::line(img, a, b, cv::Scalar(20, 20, 20), t + 2, cv::LINE_8);
    for (const auto& [a, b] : segs) cv::line(img, a, b, cv::Scalar(255, 255, 255), t, cv::LINE_8);
  }
  cv::rectangle(img, {L.plot.x - 1, L.plot.y - 1, L.plot.width + 2, L.plot.height + 2}, kBlack, 1);

  // ticks: at round values between the cell centres (or at cell centres)
  for (std::size_t k = 0; k < L.xtick_at.size(); ++k) {
    const int x = int(std::lround(L.plot.x + (L.xtick_at[k] + 0.5) * L.cw)), y = L.plot.y + L.plot.height;
    cv::line(img, {x, y}, {x, y + kTick}, kBlack, 1);
    draw_text(img, L.xtick_label[k], {x, L.xticks.y}, kTickScale, 0, -1);
  }
  for (std::size_t k = 0; k < L.ytick_at.size(); ++k) {
    const int y = int(std::lround(L.plot.y + L.plot.height - (L.ytick_at[k] + 0.5) * L.ch)), x = L.plot.x;
    cv::line(img, {x - kTick, y}, {x, y}, kBlack, 1);
    draw_text(img, L.ytick_label[k], {L.plot.x - kTick - 3, y}, kTickScale, 1, 0);
  }
  const int label_h = text_box("Ag", kLabelScale).height;
  draw_text(img, s.xname, {L.plot.x + L.plot.width / 2, L.xticks.y + L.xticks.height + 8}, kLabelScale, 0,
            -1);
  draw_text_up(img, s.yname, {L.yticks.x - 8 - label_h / 2, L.plot.y + L.plot.height / 2}, kLabelScale);

  if (!s.categories.empty()) {
    // a categorical key: one block per category, bottom to top in the order given
    const int n = int(s.categories.size());
    for (int k = 0; k < n; ++k) {
      const int h = std::min(L.bar.height / n, 40);  // blocks stacked from the top, bounce on top
      const int y0 = L.bar.y + (n - 1 - k) * h, y1 = y0 + h;
      const cv::Vec3b c = viridis((s.categories[std::size_t(k)].first - s.lo) / span);
      img(cv::Rect(L.bar.x, y0, L.bar.width, y1 - y0)).setTo(cv::Scalar(c[0], c[1], c[2]));
      cv::rectangle(img, {L.bar.x - 1, y0 - 1, L.bar.width + 2, y1 - y0 + 2}, kBlack, 1);
      draw_text(img, s.categories[std::size_t(k)].second, {L.bar.x + L.bar.width + 6, (y0 + y1) / 2},
                kTickScale, -1, 0);
    }
  } else {
    // colour bar: row k from the bottom shows index round(255 k / (h - 1))
    for (int k = 0; k < L.bar.height; ++k) {
      const cv::Vec3b c = viridis(L.bar.height > 1 ? double(k) / (L.bar.height - 1) : 0.0);
      const int y = L.bar.y + L.bar.height - 1 - k;
      cv::line(img, {L.bar.x, y}, {L.bar.x + L.bar.width - 1, y}, cv::Scalar(c[0], c[1], c[2]), 1);
    }
    cv::rectangle(img, {L.bar.x - 1, L.bar.y - 1, L.bar.width + 2, L.bar.height + 2}, kBlack, 1);
    int bar_w = 0;
    for (double t : nice_ticks(s.lo, s.hi, std::max(2, L.bar.height / 40))) {
      const int y = int(std::lround(L.bar.y + L.bar.height - 1 - (t - s.lo) / span * (L.bar.height - 1)));
      cv::line(img, {L.bar.x + L.bar.width, y}, {L.bar.x + L.bar.width + kTick, y}, kBlack, 1);
      const std::string lab = fmt_num(t);
      draw_text(img, lab, {L.bar.x + L.bar.width + kTick + 3, y}, kTickScale, -1, 0);
      bar_w = std::max(bar_w, text_box(lab, kTickScale).width);
    }
    draw_text_up(img, s.bar_label,
                 {L.bar.x + L.bar.width + kTick + 3 + bar_w + 10 + label_h / 2, L.bar.y + L.bar.height / 2},
                 kLabelScale);
  }
  // legend
  const Legend leg = legend_of(s);
  int leg_w = 0;
  for (const auto& l : leg.labels) leg_w += kSwatch + 6 + text_box(l, kTickScale).width + 20;
  const bool one_row = leg_w + 28 <= img.cols;
  int x = one_row ? (img.cols - leg_w) / 2 : 14, y = L.legend_y;
  const int row_h = std::max(text_box("Ag", kTickScale).height, 14) + 10;
  for (std::size_t i = 0; i < leg.labels.size(); ++i) {
    const cv::Rect sw(x, y, kSwatch, 14);
    if (leg.kinds[i] == 0) {
      img(sw).setTo(cv::Scalar(kFailFill[0], kFailFill[1], kFailFill[2]));
      for (int yy = 0; yy < sw.height; ++yy)
        for (int xx = 0; xx < sw.width; ++xx)
          if ((xx + yy) % 7 == 0) img.at<cv::Vec3b>(sw.y + yy, sw.x + xx) = kFailHatch;
      cv::rectangle(img, sw, cv::Scalar(90, 90, 90), 1);
    } else if (leg.kinds[i] == 1) {
      img(sw).setTo(cv::Scalar(viridis(0.3)[0], viridis(0.3)[1], viridis(0.3)[2]));
      cv::line(img, {sw.x, sw.y + 7}, {sw.x + sw.width - 1, sw.y + 7}, cv::Scalar(20, 20, 20), 4);
      cv::line(img, {sw.x, sw.y + 7}, {sw.x + sw.width - 1, sw.y + 7}, kWhite, 2);
    } else {
      cv::rectangle(img, sw, cv::Scalar(90, 90, 90), 1);
    }
    draw_text(img, leg.labels[i], {x + kSwatch + 6, y + 7}, kTickScale, -1, 0);
    if (one_row) {
      x += kSwatch + 6 + text_box(leg.labels[i], kTickScale).width + 20;
    } else {
      y += row_h;
    }
  }
  return img;
}

const char* grid_map_file(GridQuantity q) {
  switch (q) {
    case GridQuantity::p:
      return "phase_p.png";
    case GridQuantity::bounce:
      return "phase_bounce.png";
    case GridQuantity::cost_locomotion:
      return "cost_locomotion.png";
    case GridQuantity::cost_transport:
      return "cost_transport.png";
  }
  return "map.png";
}

GridMapSpec grid_map_spec(const Sweep& sw, GridQuantity q) {
  GridMapSpec s;
  s.xname = axis_symbol(sw.axes.at(0).name);
  s.yname = axis_symbol(sw.axes.at(1).name);
  s.xpi = is_angle_axis(sw.axes[0].name);
  s.ypi = is_angle_axis(sw.axes[1].name);
  s.xv = sw.axes[0].values;
  s.yv = sw.axes[1].values;
  const GridField fail = grid_field(sw, "fail_fraction");
  s.failed.resize(fail.value.size());
  for (std::size_t i = 0; i < fail.value.size(); ++i) s.failed[i] = fail.value[i] >= 0.5;
  s.contour = grid_field(sw, "bounce_fraction");
  s.contour_label = "bounce fraction = 0.5 boundary";
  std::string runs;
  if (sw.cells->has("runs")) {
    auto r = sw.cells->numbers("runs");
    double lo = INFINITY, hi = -INFINITY;
    for (double v : r)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (std::isfinite(lo))
      runs = "runs per cell = " + (lo == hi ? fmt_num(lo) : fmt_num(lo) + "-" + fmt_num(hi));
  }
  const std::string fixed = fixed_parameters(sw);
  s.subtitle = fixed.empty() ? runs : runs.empty() ? fixed : fixed + ", " + runs;
  switch (q) {
    case GridQuantity::p:
      s.title = "Order parameter $p$ (mean over runs)";
      s.value = grid_field(sw, "p_mean");
      s.bar_label = "$p$ (mean over runs)";
      break;
    case GridQuantity::bounce:
      s.title = "Fraction of runs that bounce";
      s.value = s.contour;
      s.bar_label = "bounce fraction";
      break;
    case GridQuantity::cost_locomotion:
      s.title = "Cost of locomotion (mean active power / distance)";
      s.value = grid_field(sw, "cost_mean");
      s.bar_label = "cost of locomotion";
      break;
    case GridQuantity::cost_transport:
      s.title = "Cost of transport (active work / distance)";
      s.value = grid_field(sw, "cot_mean");
      s.bar_label = "cost of transport";
      break;
  }
  if (q == GridQuantity::cost_locomotion || q == GridQuantity::cost_transport) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < s.value.value.size(); ++i)
      if (!s.failed[i] && std::isfinite(s.value.value[i]))
        lo = std::min(lo, s.value.value[i]), hi = std::max(hi, s.value.value[i]);
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi <= lo) hi = lo + 1;
    s.lo = lo;
    s.hi = hi;
  }
  return s;
}

}  // namespace podia::render
