#include "render/sweep_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "render/plot.hpp"

namespace podia::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const cv::Scalar kBlue{180, 110, 30}, kRed{40, 40, 200}, kGreen{60, 150, 40}, kGrey{150, 150, 150},
    kOrange{20, 130, 230};

struct Stat {
  double mean = kNaN, std = kNaN;
  int n = 0;
};
Stat stat(const std::vector<double>& v) {
  Stat s;
  double sum = 0, sq = 0;
  for (double x : v)
    if (std::isfinite(x)) sum += x, sq += x * x, ++s.n;
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  s.std = s.n > 1 ? std::sqrt(std::max(0.0, (sq - s.n * s.mean * s.mean) / (s.n - 1))) : 0.0;
  return s;
}

std::string axis_label(const std::string& name) { return axis_symbol(name); }

std::vector<std::string> figure_title(const std::string& first, const Sweep& s, int width) {
  std::vector<std::string> t{first};
  for (auto& l : wrap_text(fixed_parameters(s), ", ", kTitleScale, width - 24))
    if (!l.empty()) t.push_back(l);
  return t;
}

Axes make_axes(const cv::Rect& r, cv::Vec2d xr, cv::Vec2d yr) {
  Axes a;
  a.r = r;
  a.x0 = xr[0];
  a.x1 = xr[1];
  a.y0 = yr[0];
  a.y1 = yr[1];
  return a;
}

/// Deterministic jitter in [-0.5, 0.5) from a run number.
double jitter(std::size_t i) { return double((i * 2654435761u) % 1000u) / 1000.0 - 0.5; }

}  // namespace

cv::Mat robustness_figure(const Sweep& s) {
  if (!s.results) throw std::runtime_error(s.dir + "/results.csv: missing (needed for a Monte Carlo figure)");
  if (s.axes.empty()) throw std::runtime_error(s.dir + "/sweep.json: no axis");
  const Table& t = *s.results;
  const std::string axis = s.axes[0].name;
  const std::vector<double> noise = t.numbers(axis);
  const auto& status = t.text("status");
  std::vector<double> levels = s.axes[0].values;
  if (levels.empty()) throw std::runtime_error(s.dir + ": the noise axis has no values");

  double spacing = INFINITY;
  for (std::size_t i = 1; i < levels.size(); ++i)
    spacing = std::min(spacing, std::abs(levels[i] - levels[i - 1]));
  if (!std::isfinite(spacing) || spacing == 0) spacing = std::max(0.05, std::abs(levels[0]) * 0.2);
  const double jw = 0.35 * spacing;
  auto level_of = [&](double v) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < levels.size(); ++k)
      if (std::abs(levels[k] - v) < std::abs(levels[best] - v)) best = k;
    return best;
  };

  std::string window = "the metric window";
  if (s.measure.is_object() && s.measure.contains("metric_from") && s.measure.contains("metric_to") &&
      s.measure["metric_from"].is_number() && s.measure["metric_to"].is_number())
    window = "[" + fmt_num(s.measure["metric_from"].get<double>()) + ", " +
             fmt_num(s.measure["metric_to"].get<double>()) + "]";
  struct Metric {
    std::string column, title, ylabel;
  };
  const Metric metrics[] = {
      {"", "failure rate (95% Wilson interval; k / n above each level)", "fraction of runs failed"},
      {"mean_p", "order parameter $p$, mean over " + window, "$p$"},
      // the whole run's displacement, as the paper reports it (a folder written before x_total
      // existed: the metric window's)
      t.has("x_total")
          ? Metric{"x_total", "$x$-displacement over the whole run, $x(t_{end}) - x(0)$", "$Delta x$"}
          : Metric{"x_displacement", "$x$-displacement over " + window, "$Delta x$"},
      {"mean_height", "mean height over " + window, "mean $y$"}};
  const PanelLayout probe = panel_layout(4, 2, {460, 290}, 1);
  const auto title = figure_title(
      "Robustness to " + axis_label(axis) + " (" + std::to_string(t.rows()) + " runs)", s, probe.image.width);
  const PanelLayout L = panel_layout(4, 2, {460, 290}, int(title.size()) + 1);  // + the key
  cv::Mat img(L.image, CV_8UC3, kWhite);
  draw_title(img, title);
  const cv::Scalar kRunDot(200, 150, 90), kBand(235, 210, 185), kFailMark(90, 90, 90);
  draw_legend_row(img, L.title_height - text_box("Ag", kTitleScale).height - 4,
                  {{"stable run", kRunDot, true},
                   {"failed run (own row, value not plotted)", kFailMark, true},
                   {"mean of the stable runs", kBlue},
                   {"mean $pm$ std (band)", kBand}});
  const auto [lmin, lmax] = std::minmax_element(levels.begin(), levels.end());
  const cv::Vec2d xr(*lmin - 0.7 * spacing, *lmax + 0.7 * spacing);
  const bool xpi = is_angle_axis(axis);
  constexpr int kFailRow = 30;  // height of the failed runs' row under a metric panel

  for (int m = 0; m < 4; ++m) {
    std::vector<double> mx(levels.size()), mean(levels.size(), kNaN), lo(levels.size(), kNaN),
        hi(levels.size(), kNaN);
    for (std::size_t k = 0; k < levels.size(); ++k) mx[k] = levels[k];
    std::vector<double> ok_x, ok_y, bad_x;
    std::vector<int> runs(levels.size(), 0), fails(levels.size(), 0);
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (std::isfinite(noise[i])) {
        const std::size_t k = level_of(noise[i]);
        ++runs[k];
        fails[k] += status[i] != "ok";
      }
    cv::Rect main = L.plots[std::size_t(m)];
    if (m == 0) {
      for (std::size_t k = 0; k < levels.size(); ++k) {
        const int n = runs[k];
        if (n == 0) continue;
        const double p = double(fails[k]) / n, z = 1.959963984540054, z2 = z * z;
        const double c = (p + z2 / (2 * n)) / (1 + z2 / n),
                     h = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
        mean[k] = p;
        lo[k] = std::max(0.0, c - h);
        hi[k] = std::min(1.0, c + h);
      }
    } else {
      main.height -= kFailRow;
      const std::vector<double> v = t.numbers(metrics[m].column);
      std::vector<std::vector<double>> per(levels.size());
      for (std::size_t i = 0; i < t.rows(); ++i) {
        if (!std::isfinite(noise[i])) continue;
        const std::size_t k = level_of(noise[i]);
        const double x = levels[k] + jw * jitter(i);
        if (status[i] == "ok") {
          per[k].push_back(v[i]);
          ok_x.push_back(x), ok_y.push_back(v[i]);
        } else {
          bad_x.push_back(x);
        }
      }
      for (std::size_t k = 0; k < levels.size(); ++k) {
        const Stat st = stat(per[k]);
        mean[k] = st.mean;
        lo[k] = st.mean - st.std;
        hi[k] = st.mean + st.std;
      }
    }
    cv::Vec2d yr = m == 0 ? cv::Vec2d(-0.03, 1.12)
                          : auto_range(
                                [&] {
                                  std::vector<double> all(ok_y);
                                  all.insert(all.end(), lo.begin(), lo.end());
                                  all.insert(all.end(), hi.begin(), hi.end());
                                  return all;
                                }(),
                                0.08);
    Axes ax = make_axes(main, xr, yr);
    ax.xpi = xpi;
    if (m == 0) {
      draw_axes(img, ax, axis_label(axis), metrics[m].ylabel, metrics[m].title, {},
                {0.0, 0.25, 0.5, 0.75, 1.0});
    } else {
      // the x axis goes under the failed runs' row: draw the metric without x labels, then the row
      ax.xtick_labels = false;
      draw_axes(img, ax, "", metrics[m].ylabel, metrics[m].title, {}, {});
      Axes row = make_axes({main.x, main.y + main.height, main.width, kFailRow}, xr, {0, 1});
      row.xpi = xpi;
      draw_axes(img, row, axis_label(axis), "", "", {}, {-1.0});
      draw_text(img, "failed", {row.r.x - 8, row.r.y + row.r.height / 2}, kTickScale, 1, 0, kFailMark);
      plot_dots(img, row, bad_x, std::vector<double>(bad_x.size(), 0.5), kFailMark, 3);
    }
    fill_band(img, ax, mx, lo, hi, kBlue, 0.22);
    plot_dots(img, ax, ok_x, ok_y, kRunDot, 3);
    plot_line(img, ax, mx, mean, kBlue, 2);
    plot_dots(img, ax, mx, mean, kBlue, 3);
    if (m == 0)
      for (std::size_t k = 0; k < levels.size(); ++k)
        if (runs[k])
          draw_text(img, std::to_string(fails[k]) + "/" + std::to_string(runs[k]),
                    {int(std::lround(ax.px(levels[k]))), int(std::lround(ax.py(hi[k]))) - 4}, 0.38, 0, 1,
                    cv::Scalar(60, 60, 60));
  }
  return img;
}

cv::Mat line_sweep_figure(const Sweep& s) {
  if (!s.cells) throw std::runtime_error(s.dir + "/cells.csv: missing");
  if (s.axes.empty()) throw std::runtime_error(s.dir + "/sweep.json: no axis");
  const Table& t = *s.cells;
  const std::string axis = s.axes[0].name;
  const std::vector<double> x = t.numbers(axis);
  // cells in axis order
  std::vector<std::size_t> order(t.rows());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  auto col = [&](const std::string& name) {
    const auto v = t.numbers(name);
    std::vector<double> o(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) o[i] = v[order[i]];
    return o;
  };
  const auto xs = col(axis);
  const PanelLayout probe = panel_layout(5, 3, {400, 240}, 1);
  const auto title =
      figure_title("Sweep over " + axis + " (" + std::to_string(t.rows()) + " cells)", s, probe.image.width);
  const PanelLayout L = panel_layout(5, 3, {400, 240}, int(title.size()) + 1);  // + the key
  cv::Mat img(L.image, CV_8UC3, kWhite);
  draw_title(img, title);
  draw_legend_row(img, L.title_height - text_box("Ag", kTitleScale).height - 4,
                  {{"failed", kGrey}, {"crawl", kGreen}, {"bounce", kRed}, {"mean $pm$ std (band)", kBlue}});
  const cv::Vec2d xr = auto_range(xs, 0.04);

  {  // gait fractions
    Axes ax = make_axes(L.plots[0], xr, {-0.03, 1.03});
    ax.xpi = is_angle_axis(axis);
    draw_axes(img, ax, axis_label(axis), "fraction of runs", "gait fractions");
    const std::pair<const char*, cv::Scalar> series[] = {
        {"fail_fraction", kGrey}, {"crawl_fraction", kGreen}, {"bounce_fraction", kRed}};
    for (const auto& [name, c] : series) {
      const auto v = col(name);
      plot_line(img, ax, xs, v, c, 2);
      plot_dots(img, ax, xs, v, c, 3);
    }
  }
  auto band_panel = [&](int k, const char* mean, const char* sd, const char* ylabel, const char* ttl,
                        cv::Scalar c) {
    const auto m = col(mean);
    std::vector<double> lo(m.size(), kNaN), hi(m.size(), kNaN);
    if (sd && t.has(sd)) {
      const auto s2 = col(sd);
      for (std::size_t i = 0; i < m.size(); ++i) lo[i] = m[i] - s2[i], hi[i] = m[i] + s2[i];
    }
    std::vector<double> all(m);
    all.insert(all.end(), lo.begin(), lo.end());
    all.insert(all.end(), hi.begin(), hi.end());
    Axes ax = make_axes(L.plots[std::size_t(k)], xr, auto_range(all, 0.08));
    ax.xpi = is_angle_axis(axis);
    draw_axes(img, ax, axis_label(axis), ylabel, ttl);
    fill_band(img, ax, xs, lo, hi, c, 0.22);
    plot_line(img, ax, xs, m, c, 2);
    plot_dots(img, ax, xs, m, c, 3);
  };
  band_panel(1, "p_mean", "p_std", "$p$", "order parameter $p$ (mean $pm$ std)", kBlue);
  band_panel(2, "speed_mean", "speed_std", "mean speed", "mean speed (mean $pm$ std)", kGreen);
  band_panel(3, "cost_mean", nullptr, "cost of locomotion", "cost of locomotion (mean)", kOrange);
  band_panel(4, "cot_mean", nullptr, "cost of transport", "cost of transport (mean)", kRed);
  return img;
}

}  // namespace podia::render
