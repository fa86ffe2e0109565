#include "render/run_figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "render/plot.hpp"

namespace podia::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
const cv::Scalar kBlue{180, 110, 30}, kSand{120, 170, 200}, kDarkSand{60, 110, 150}, kRed{40, 40, 200};

Axes make_axes(const cv::Rect& r, cv::Vec2d xr, cv::Vec2d yr) {
  Axes a;
  a.r = r;
  a.x0 = xr[0], a.x1 = xr[1], a.y0 = yr[0], a.y1 = yr[1];
  return a;
}

/// Index of the first sample with t >= t0.
std::size_t first_at(const std::vector<double>& t, double t0) {
  return std::size_t(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
}

std::vector<double> slice(const std::vector<double>& v, std::size_t a, std::size_t b) {
  return {v.begin() + std::ptrdiff_t(a), v.begin() + std::ptrdiff_t(b)};
}

}  // namespace

Spectrum y_spectrum(const RunData& r) {
  Spectrum s;
  const double tb = r.t.front(), te = r.t.back();
  if (te >= 100.0 && tb <= 50.0)
    s.t0 = 50.0, s.t1 = 100.0;
  else
    s.t0 = 0.5 * (tb + te), s.t1 = te;
  const std::size_t a = first_at(r.t, s.t0), b = std::min(r.t.size(), first_at(r.t, s.t1 + 1e-9));
  if (b < a + 8) return s;
  std::vector<double> d;
  for (std::size_t i = a + 1; i < b; ++i) d.push_back(r.t[i] - r.t[i - 1]);
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  const double dt = d[d.size() / 2];
  if (!(dt > 0)) return s;
  const int n = int(std::floor((r.t[b - 1] - r.t[a]) / dt + 1e-9)) + 1;
  cv::Mat y(1, n, CV_64F);
  std::size_t j = a;
  double mean = 0;
  for (int k = 0; k < n; ++k) {  // linear interpolation onto the uniform grid
    const double tk = r.t[a] + k * dt;
    while (j + 2 < b && r.t[j + 1] < tk) ++j;
    const double u = std::clamp((tk - r.t[j]) / std::max(1e-300, r.t[j + 1] - r.t[j]), 0.0, 1.0);
    const double v = r.y[j] + u * (r.y[j + 1] - r.y[j]);
    y.at<double>(0, k) = std::isfinite(v) ? v : 0.0;
    mean += y.at<double>(0, k);
  }
  // least-squares line removed (not only the mean), so a climb over stairs or a slow drift
  // does not bury the oscillation in the lowest bins
  mean /= n;
  double sxy = 0, sxx = 0;
  for (int k = 0; k < n; ++k) {
    const double u = k - 0.5 * (n - 1);
    sxy += u * (y.at<double>(0, k) - mean);
    sxx += u * u;
  }
  const double slope = sxx > 0 ? sxy / sxx : 0.0;
  for (int k = 0; k < n; ++k) y.at<double>(0, k) -= mean + slope * (k - 0.5 * (n - 1));
  cv::Mat Y;
  cv::dft(y, Y, cv::DFT_COMPLEX_OUTPUT);
  for (int k = 1; k <= n / 2; ++k) {
    const cv::Vec2d c = Y.at<cv::Vec2d>(0, k);
    s.freq.push_back(k / (n * dt));
    s.amp.push_back(2.0 * std::hypot(c[0], c[1]) / n);
  }
  return s;
}

cv::Mat run_figure(const RunData& r) {
  const std::size_t ns = r.samples();
  const int N = r.feet;
  const double tb = r.t.front(), te = r.t.back();
  const cv::Size plot{520, 210};
  const std::string head = "Run " + r.label + (r.status.empty() ? "" : " (" + r.status + ")");
  PanelLayout L = panel_layout(8, 2, plot, 1);
  std::vector<std::string> title{head};
  for (auto& l : wrap_text(r.params, ", ", kTitleScale, L.image.width - 24)) title.push_back(l);
  L = panel_layout(8, 2, plot, int(title.size()));
  cv::Mat img(L.image, CV_8UC3, kWhite);
  draw_title(img, title);
  auto foot_color = [&](int n) { return series_color(n, N); };

  // 0: path of the centre of mass over the terrain
  {
    cv::Vec2d xr = auto_range(r.x, 0.02);
    std::vector<double> tx, ty;
    r.terrain.outline(xr[0], xr[1], 800, tx, ty);
    cv::Vec2d yr = merge_range(auto_range(r.y, 0.0), auto_range(ty, 0.0));
    yr = {yr[0] - 0.08 * (yr[1] - yr[0]), yr[1] + 0.08 * (yr[1] - yr[0])};
    const Axes ax = make_axes(L.plots[0], xr, yr);
    // ground filled below the terrain line
    std::vector<double> floor(tx.size(), yr[0] - 1.0);
    fill_band(img, ax, tx, floor, ty, kSand, 0.6);
    draw_axes(img, ax, "x", "y", "centre of mass path (x, y) over the terrain");
    plot_line(img, ax, tx, ty, kDarkSand, 2);
    plot_line(img, ax, r.x, r.y, kBlue, 1);
  }
  // 1: tilt
  {
    const Axes ax = make_axes(L.plots[1], {tb, te}, auto_range(r.beta, 0.08));
    draw_axes(img, ax, "t", "beta (rad)", "body tilt beta(t)");
    plot_line(img, ax, r.t, r.beta, kBlue, 1);
  }
  // 2-4: per-foot quantities over the last 5 time units, where individual strokes can be told
  // apart (a crawl steps about twice per time unit)
  const double w0 = std::max(tb, te - 5.0);
  const std::size_t a = first_at(r.t, w0);
  const std::string win = ", t in [" + fmt_num(r.t[a], 3) + ", " + fmt_num(te, 3) + "]";
  auto foot_panel = [&](int k, const std::vector<std::vector<double>>& q, bool sine, const char* ylabel,
                        const std::string& ttl, std::vector<double> marks) {
    std::vector<std::vector<double>> v(q.size());
    std::vector<double> all(marks);
    for (std::size_t n = 0; n < q.size(); ++n) {
      v[n] = slice(q[n], a, ns);
      if (sine)
        for (auto& e : v[n]) e = std::sin(e);
      all.insert(all.end(), v[n].begin(), v[n].end());
    }
    const Axes ax = make_axes(L.plots[std::size_t(k)], {r.t[a], te}, auto_range(all, 0.06));
    draw_axes(img, ax, "t", ylabel, ttl);
    const auto ts = slice(r.t, a, ns);
    for (double m : marks) plot_line(img, ax, {r.t[a], te}, {m, m}, cv::Scalar(150, 150, 150), 1);
    for (std::size_t n = 0; n < v.size(); ++n) plot_line(img, ax, ts, v[n], foot_color(int(n)), 1);
  };
  foot_panel(2, r.theta, true, "sin theta_n", "foot angles sin theta_n(t)" + win, {});
  foot_panel(3, r.l, false, "l_n", "foot lengths l_n(t) (gaps: detached)" + win, {r.l_min, r.l_max});
  foot_panel(4, r.fa, false, "F_a,n", "active forces F_a,n(t) (> 0 push, < 0 pull)" + win, {0.0});

  // 5: order parameter
  std::vector<double> p(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    std::vector<double> ang(static_cast<std::size_t>(N));
    for (int n = 0; n < N; ++n) ang[std::size_t(n)] = r.theta[std::size_t(n)][i];
    p[i] = order_parameter(ang, kPi / 50);
  }
  {
    const double m0 = te >= 100.0 ? 80.0 : tb + 0.8 * (te - tb);
    double sum = 0;
    int cnt = 0;
    for (std::size_t i = first_at(r.t, m0); i < ns; ++i)
      if (std::isfinite(p[i])) sum += p[i], ++cnt;
    const Axes ax = make_axes(L.plots[5], {tb, te}, {0.0, 1.05});
    draw_axes(img, ax, "t", "p",
              "order parameter p(t); mean over [" + fmt_num(m0, 3) + ", " + fmt_num(te, 3) +
                  "] = " + (cnt ? fmt_num(sum / cnt, 3) : std::string("nan")));
    plot_line(img, ax, r.t, p, kBlue, 1);
  }
  // 6: spectrum of y
  {
    const Spectrum s = y_spectrum(r);
    std::string ttl = "|FFT| of y (detrended), t in [" + fmt_num(s.t0, 3) + ", " + fmt_num(s.t1, 3) + "]";
    if (s.freq.empty()) {
      const Axes ax = make_axes(L.plots[6], {0, 1}, {0, 1});
      draw_axes(img, ax, "frequency", "|Y|", ttl + ": too few samples");
    } else {
      double total = 0, acc = 0, peak = 0;
      std::size_t kp = 0;
      for (std::size_t k = 0; k < s.amp.size(); ++k) {
        total += s.amp[k] * s.amp[k];
        if (s.amp[k] > peak) peak = s.amp[k], kp = k;
      }
      std::size_t kmax = s.amp.size() - 1;
      for (std::size_t k = 0; k < s.amp.size(); ++k) {
        acc += s.amp[k] * s.amp[k];
        if (acc >= 0.995 * total) {
          kmax = k;
          break;
        }
      }
      const double fmax =
          std::min(s.freq.back(), std::max({1.4 * s.freq[kmax], 1.5 * s.freq[kp],
                                            s.freq[std::min<std::size_t>(s.freq.size() - 1, 9)]}));
      const Axes ax = make_axes(L.plots[6], {0.0, fmax}, {0.0, std::max(peak, 1e-12) * 1.12});
      draw_axes(img, ax, "frequency (1 / time)", "amplitude of y",
                ttl + ", peak at f = " + fmt_num(s.freq[kp], 3));
      std::vector<double> f{0.0}, m{0.0};
      f.insert(f.end(), s.freq.begin(), s.freq.end());
      m.insert(m.end(), s.amp.begin(), s.amp.end());
      plot_line(img, ax, f, m, kBlue, 1);
      plot_dots(img, ax, {s.freq[kp]}, {s.amp[kp]}, kRed, 4);
    }
  }
  // 7: unit-circle snapshot of the scaled angles pi theta_n / theta_max
  {
    const cv::Rect pr = L.plots[7];
    const double ts = te >= 50.0 && tb <= 50.0 ? 50.0 : 0.5 * (tb + te);
    const std::size_t i = std::min(ns - 1, first_at(r.t, ts));
    double tmax = 0;
    for (const auto& th : r.theta)
      for (double v : th)
        if (std::isfinite(v)) tmax = std::max(tmax, std::abs(v));
    if (tmax == 0) tmax = 1;
    const int side = pr.height;
    const cv::Point c(pr.x + side / 2 + 10, pr.y + side / 2);
    const int rad = side / 2 - 14;
    cv::rectangle(img, pr, kBlack, 1);
    cv::circle(img, c, rad, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    cv::line(img, {c.x - rad - 6, c.y}, {c.x + rad + 6, c.y}, kGridGrey, 1);
    cv::line(img, {c.x, c.y - rad - 6}, {c.x, c.y + rad + 6}, kGridGrey, 1);
    std::vector<double> ang;
    for (int n = 0; n < N; ++n) {
      const double th = r.theta[std::size_t(n)][i];
      ang.push_back(th);
      if (!std::isfinite(th)) continue;
      const double phi = kPi * th / tmax;
      const cv::Point q(int(std::lround(c.x + rad * std::cos(phi))),
                        int(std::lround(c.y - rad * std::sin(phi))));
      cv::circle(img, q, 6, foot_color(n), cv::FILLED, cv::LINE_AA);
      cv::circle(img, q, 6, kBlack, 1, cv::LINE_AA);
    }
    draw_text(img,
              "foot angles on the unit circle at t = " + fmt_num(r.t[i], 4) +
                  ", p = " + fmt_num(order_parameter(ang, kPi / 50), 3),
              {pr.x + pr.width / 2, pr.y - 6}, kLabelScale, 0, 1);
    // foot colour key in the free space to the right
    const int kx = c.x + rad + 40;
    draw_text(img, "phi_n = pi theta_n / theta_max", {kx, pr.y + 8}, kTickScale, -1, -1);
    draw_text(img, "theta_max = " + fmt_num(tmax, 3) + " rad (whole run)", {kx, pr.y + 26}, kTickScale, -1,
              -1);
    draw_text(img, "foot colours (all panels):", {kx, pr.y + 48}, kTickScale, -1, -1);
    const int rows = std::max(1, (pr.height - 76) / 16);
    const int shown = std::min(N, 2 * rows);
    if (shown == N) {
      for (int n = 0; n < N; ++n) {
        const int col = n / rows, row = n % rows;
        const cv::Point at(kx + col * 90, pr.y + 76 + row * 16);
        cv::line(img, {at.x, at.y}, {at.x + 18, at.y}, foot_color(n), 3, cv::LINE_AA);
        draw_text(img, "foot " + std::to_string(n), {at.x + 24, at.y}, kTickScale, -1, 0);
      }
    } else {  // many feet: a hue ramp from foot 0 to foot N-1
      const int w = pr.x + pr.width - kx - 20;
      for (int k = 0; k < w; ++k)
        cv::line(img, {kx + k, pr.y + 72}, {kx + k, pr.y + 86},
                 foot_color(int(std::lround(double(k) / (w - 1) * (N - 1)))), 1);
      draw_text(img, "foot 0", {kx, pr.y + 92}, kTickScale, -1, -1);
      draw_text(img, "foot " + std::to_string(N - 1), {kx + w, pr.y + 92}, kTickScale, 1, -1);
    }
  }
  return img;
}

}  // namespace podia::render
