#include "render/run_figure.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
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

FootState foot_state(const RunData& r, int n, std::size_t i) {
  const double l = r.l[std::size_t(n)][i], th = r.theta[std::size_t(n)][i], f = r.fa[std::size_t(n)][i];
  if (!std::isfinite(l)) return FootState::detached;
  if (std::isfinite(f) && f > 0) return FootState::push;
  if (std::isfinite(f) && f < 0) return FootState::pull;
  // no active force: the control law's side (a foot ahead pulls)
  return std::isfinite(th) && r.direction * std::sin(th) > 0 ? FootState::pull : FootState::push;
}

cv::Scalar foot_state_color(FootState s) {
  switch (s) {
    case FootState::push:
      return {190, 110, 30};  // blue
    case FootState::pull:
      return {45, 45, 205};  // red
    case FootState::detached:
      return {225, 225, 225};  // light grey
  }
  return kWhite;
}

std::vector<std::string> run_figure_panels(const RunData& r) {
  std::vector<std::string> p{"snapshots", "path"};
  if (tilt_matters(r)) p.push_back("tilt");
  for (const char* k : {"angles", "lengths", "forces", "pulling", "raster"}) p.push_back(k);
  if (r.t.back() - r.t.front() > 15.0) p.push_back("raster-end");  // a zoom only where it zooms
  if (r.feet > 2) p.push_back("order");
  p.push_back("spectrum");
  p.push_back("circle");
  return p;
}

bool tilt_matters(const RunData& r) {
  if (r.feet < 2 || r.spacing <= 0) return false;  // a point mass: beta stays frozen
  for (double b : r.beta)
    if (std::isfinite(b) && std::abs(b) > 1e-12) return true;
  return false;
}

namespace {

/// Foot labels and colours: foot n is "n + 1" (1 .. N, as the paper numbers them).
std::string foot_name(int n) { return std::to_string(n + 1); }

/// The body as the movie draws it (a dome on the axis, tilted by beta) and its feet, on axes `ax`
/// with equal scales. Feet coloured by state.
void draw_body(cv::Mat& img, const Axes& ax, const RunData& r, std::size_t i, const cv::Scalar& body,
               const cv::Scalar& edge) {
  cv::Mat roi = img(ax.r);
  auto P = [&](double x, double y) {
    return cv::Point(int(std::lround((ax.px(x) - ax.r.x) * 8)), int(std::lround((ax.py(y) - ax.r.y) * 8)));
  };
  const double bx = r.x[i], by = r.y[i], beta = std::isfinite(r.beta[i]) ? r.beta[i] : 0.0;
  const double c = std::cos(beta), s = std::sin(beta);
  for (int n = 0; n < r.feet; ++n) {
    const double d = r.offset(n), px = bx + d * c, py = by + d * s;
    const double th = r.theta[std::size_t(n)][i], l = r.l[std::size_t(n)][i];
    const FootState st = foot_state(r, n, i);
    if (st != FootState::detached && std::isfinite(th)) {
      cv::line(roi, P(px, py), P(px + l * std::sin(th), py - l * std::cos(th)), foot_state_color(st), 2,
               cv::LINE_AA, 3);
    } else {
      const double a = std::isfinite(th) ? th : 0.0;
      cv::line(roi, P(px, py), P(px + 0.35 * std::sin(a), py - 0.35 * std::cos(a)), cv::Scalar(150, 150, 150),
               1, cv::LINE_AA, 3);
    }
  }
  const double D = std::max(r.body_length, 0.0);
  if (D > 0) {
    const double H = 0.11 * D, under = 0.25 * H;  // the movie's body shape, in the run's own length unit
    std::vector<cv::Point> poly;
    const int m = 40;
    for (int k = 0; k <= m; ++k) {
      const double u = -1.0 + 2.0 * k / m, e = std::sqrt(std::max(0.0, 1 - u * u));
      const double xl = 0.5 * D * u, yl = H * std::pow(e, 1.3) * (1 - 0.08 * u);
      poly.push_back(P(bx + xl * c - yl * s, by + xl * s + yl * c));
    }
    for (int k = m; k >= 0; --k) {
      const double u = -1.0 + 2.0 * k / m, e = std::sqrt(std::max(0.0, 1 - u * u));
      const double xl = 0.5 * D * u, yl = -under * std::pow(e, 1.6);
      poly.push_back(P(bx + xl * c - yl * s, by + xl * s + yl * c));
    }
    cv::fillPoly(roi, std::vector<std::vector<cv::Point>>{poly}, body, cv::LINE_AA, 3);
    cv::polylines(roi, poly, true, edge, 1, cv::LINE_AA, 3);
  } else {  // a point mass
    cv::circle(roi, P(bx, by), 5 * 8, body, cv::FILLED, cv::LINE_AA, 3);
    cv::circle(roi, P(bx, by), 5 * 8, edge, 1, cv::LINE_AA, 3);
  }
}

/// Moving mean of v over a window of `w` time units centred on each sample (NaN skipped).
std::vector<double> moving_mean(const std::vector<double>& t, const std::vector<double>& v, double w) {
  const std::size_t n = t.size();
  std::vector<double> out(n, kNaN);
  std::size_t a = 0, b = 0;
  double sum = 0;
  int cnt = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (b < n && t[b] <= t[i] + 0.5 * w) {
      if (std::isfinite(v[b])) sum += v[b], ++cnt;
      ++b;
    }
    while (a < b && t[a] < t[i] - 0.5 * w) {
      if (std::isfinite(v[a])) sum -= v[a], --cnt;
      ++a;
    }
    if (cnt) out[i] = sum / cnt;
  }
  return out;
}

/// A foot x time raster: row n (foot 1 on top) coloured by `color(n, i)` at the sample nearest
/// each pixel column.
void draw_raster(cv::Mat& img, const Axes& ax, const RunData& r,
                 const std::function<cv::Scalar(int, std::size_t)>& color) {
  const int N = r.feet;
  const cv::Rect R = ax.r;
  for (int px = 0; px < R.width; ++px) {
    const double t = ax.x0 + (px + 0.5) / R.width * (ax.x1 - ax.x0);
    std::size_t i = first_at(r.t, t);
    if (i >= r.samples()) i = r.samples() - 1;
    if (i > 0 && t - r.t[i - 1] < r.t[i] - t) --i;
    for (int n = 0; n < N; ++n) {
      const int y0 = R.y + int(std::lround(double(n) / N * R.height)),
                y1 = R.y + int(std::lround(double(n + 1) / N * R.height));
      cv::line(img, {R.x + px, y0}, {R.x + px, std::max(y0, y1 - 1)}, color(n, i), 1);
    }
  }
}

/// Foot-number ticks for a raster (foot 1 at the top row): every foot up to 20 feet, else 1-2-5 steps.
std::vector<std::pair<int, double>> foot_ticks(const Axes& ax, int N) {
  std::vector<std::pair<int, double>> t;
  std::vector<double> v;
  if (N <= 20)
    for (int n = 1; n <= N; ++n) v.push_back(n);
  else
    v = nice_ticks(1, N, std::max(2, ax.r.height / 24));
  for (double f : v) {
    const int n = int(std::lround(f));
    if (n < 1 || n > N) continue;
    t.push_back({n, ax.r.y + (n - 0.5) / N * ax.r.height});
  }
  return t;
}

void draw_foot_axis(cv::Mat& img, const Axes& ax, int N, const std::string& title,
                    const std::string& xlabel) {
  // the x axis as draw_axes draws it, no y ticks (the feet get their own)
  Axes a = ax;
  a.y0 = 0, a.y1 = 1;
  draw_axes(img, a, xlabel, "", title, {}, {-1.0});
  int w = 0;
  for (const auto& [n, y] : foot_ticks(ax, N)) {
    cv::line(img, {ax.r.x - 4, int(y)}, {ax.r.x, int(y)}, kBlack, 1);
    const std::string s = std::to_string(n);
    draw_text(img, s, {ax.r.x - 7, int(y)}, N > 14 ? 0.36 : kTickScale, 1, 0);
    w = std::max(w, text_box(s, kTickScale).width);
  }
  draw_text_up(img, "foot $n$", {ax.r.x - 7 - w - 6 - 8, ax.r.y + ax.r.height / 2}, kLabelScale);
}

/// What every panel of run.png shares: the run (in model units and as shown), the units, the
/// image, and the time windows.
struct Figure {
  const RunData& r0;  ///< in model units (the spectrum is taken from these)
  const RunData& r;   ///< in the units shown
  const Units& u;
  cv::Mat& img;
  double T;             ///< the time unit: the windows below are in model time units
  std::size_t ns, a;    ///< samples; the first of the last 5 time units
  int N;                ///< feet
  double tb, te;        ///< first and last sample time
  bool lines;           ///< per-foot lines; beyond 10 feet the per-foot panels are rasters
  std::string tl, win;  ///< the t label; ", t in [a, te]" for the windowed panels
  std::string L(const std::string& sym) const { return u.label(sym, 'L'); }
  cv::Scalar foot_color(int n) const { return series_color(n, N); }
};

/// The snapshots' row: the body at `count` times, each in its own inset centred on it, equal scales.
struct Snapshots {
  int count = 5, gap = 34, inset_w;
  double win_w, win_below, win_above, scale;
  std::vector<std::size_t> at;
};

/// The body at the snapshots' times along its path.
void draw_snapshots(const Figure& f, const cv::Rect& rect, const Snapshots& sn) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const Units& u = f.u;
  draw_text(img,
            "the body at " + std::to_string(sn.count) + " times along its path (equal scales on both axes)",
            {rect.x + rect.width / 2, rect.y - 24}, kLabelScale, 0, 1);
  for (int k = 0; k < sn.count; ++k) {
    const std::size_t i = sn.at[std::size_t(k)];
    const cv::Rect ir(rect.x + k * (sn.inset_w + sn.gap), rect.y, sn.inset_w, rect.height);
    const double cx = std::isfinite(r.x[i]) ? r.x[i] : 0.0, cy = std::isfinite(r.y[i]) ? r.y[i] : 0.0;
    const double hh = 0.5 * ir.height / sn.scale, mid = cy + 0.5 * (sn.win_above - sn.win_below);
    Axes ax = make_axes(ir, {cx - 0.5 * sn.win_w, cx + 0.5 * sn.win_w}, {mid - hh, mid + hh});
    std::vector<double> tx, ty;
    r.terrain.outline(ax.x0, ax.x1, 300, tx, ty);
    std::vector<double> floor(tx.size(), ax.y0 - 1.0);
    fill_band(img, ax, tx, floor, ty, kSand, 0.6);
    draw_axes(img, ax, f.L("$x$"), k == 0 ? f.L("$y$") : "",
              "$t$ = " + fmt_num(r.t[i], 4) + (u.physical() ? " s" : ""));
    plot_line(img, ax, tx, ty, kDarkSand, 2);
    plot_line(img, ax, r.x, r.y, cv::Scalar(170, 170, 170), 1);
    draw_body(img, ax, r, i, cv::Scalar(90, 140, 230), cv::Scalar(30, 60, 150));
  }
}

/// The centre of mass path over the ground.
void draw_path(const Figure& f, const cv::Rect& rect) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  // y scaled on its own (the bobbing of a crawl is a few hundredths of the path's length)
  const cv::Vec2d xr = auto_range(r.x, 0.02), yr = auto_range(r.y, 0.1);
  const Axes ax = make_axes(rect, xr, yr);
  std::vector<double> tx, ty;
  r.terrain.outline(xr[0], xr[1], 800, tx, ty);
  std::vector<double> floor(tx.size(), yr[0] - 1.0);
  fill_band(img, ax, tx, floor, ty, kSand, 0.6);
  draw_axes(img, ax, f.L("$x$"), f.L("$y$"), "centre of mass path $(x, y)$, $y$ stretched");
  plot_line(img, ax, tx, ty, kDarkSand, 2);
  plot_line(img, ax, r.x, r.y, kBlue, 1);
}

/// The body tilt against time.
void draw_tilt(const Figure& f, const cv::Rect& rect) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const double tb = f.tb, te = f.te;
  const Axes ax = make_axes(rect, {tb, te}, auto_range(r.beta, 0.08));
  draw_axes(img, ax, f.tl, "$beta$ (rad)", "body tilt $beta(t)$");
  plot_line(img, ax, r.t, r.beta, kBlue, 1);
}

/// Foot angles, lengths or forces (`id`): one line a foot over the last window, or a raster.
void draw_foot_series(const Figure& f, const cv::Rect& rect, const std::string& id) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const std::size_t ns = f.ns, a = f.a;
  const int N = f.N;
  const double tb = f.tb, te = f.te;
  const Units& u = f.u;
  const auto& q = id == "angles" ? r.theta : id == "lengths" ? r.l : r.fa;
  const bool sine = id == "angles";
  if (f.lines) {
    std::vector<std::vector<double>> v(q.size());
    std::vector<double> all;
    if (id == "lengths") all = {r.l_min, r.l_max};
    if (id == "forces") all = {0.0};
    const std::vector<double> marks = all;
    for (std::size_t n = 0; n < q.size(); ++n) {
      v[n] = slice(q[n], a, ns);
      if (sine)
        for (auto& e : v[n]) e = std::sin(e);
      all.insert(all.end(), v[n].begin(), v[n].end());
    }
    const Axes ax = make_axes(rect, {r.t[a], te}, auto_range(all, 0.06));
    const std::string ttl = sine              ? "foot angles $sin theta_n(t)$"
                            : id == "lengths" ? "foot lengths $l_n(t)$ (gaps: detached)"
                                              : "active forces $F_{a,n}(t)$ (> 0 push, < 0 pull)";
    draw_axes(img, ax, f.tl,
              sine              ? "$sin theta_n$"
              : id == "lengths" ? f.L("$l_n$")
                                : u.label("$F_{a,n}$", 'F'),
              ttl + f.win);
    const auto ts = slice(r.t, a, ns);
    for (double m : marks) plot_line(img, ax, {r.t[a], te}, {m, m}, cv::Scalar(150, 150, 150), 1);
    for (std::size_t n = 0; n < v.size(); ++n) plot_line(img, ax, ts, v[n], f.foot_color(int(n)), 1);
  } else {  // many feet: a foot x time raster of the quantity, viridis, whole run
    std::vector<double> all;
    for (const auto& f : q)
      for (double e : f) all.push_back(sine ? std::sin(e) : e);
    const cv::Vec2d rg = auto_range(all, 0.0);
    const Axes ax = make_axes(rect, {tb, te}, {0, 1});
    const std::string what = sine ? "$sin theta_n$" : id == "lengths" ? "$l_n$" : "$F_{a,n}$";
    draw_foot_axis(
        img, ax, N,
        what + " (viridis from " + fmt_num(rg[0], 3) + " to " + fmt_num(rg[1], 3) + "; white: detached)",
        f.tl);
    draw_raster(img, ax, r, [&](int n, std::size_t i) {
      double v = q[std::size_t(n)][i];
      if (!std::isfinite(v)) return cv::Scalar(255, 255, 255);
      if (sine) v = std::sin(v);
      const cv::Vec3b c = viridis((v - rg[0]) / (rg[1] - rg[0]));
      return cv::Scalar(c[0], c[1], c[2]);
    });
    cv::rectangle(img, ax.r, kBlack, 1);
  }
}

/// Each foot's state (push, pull, detached) against time: the whole run, or its end (`id` raster-end).
void draw_state_raster(const Figure& f, const cv::Rect& rect, const std::string& id) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const int N = f.N;
  const double T = f.T, tb = f.tb, te = f.te;
  const Units& u = f.u;
  const bool end = id == "raster-end";
  const double z0 = end ? std::max(tb, te - 10.0 * T) : tb;
  const Axes ax = make_axes(rect, {z0, te}, {0, 1});
  draw_foot_axis(img, ax, N,
                 end ? "the same over the last " + fmt_num(te - z0, 3) + (u.physical() ? " s" : " time units")
                     : "each foot's state over the whole run: push, pull or detached",
                 f.tl);
  draw_raster(img, ax, r, [&](int n, std::size_t i) { return foot_state_color(foot_state(r, n, i)); });
  cv::rectangle(img, ax.r, kBlack, 1);
}

/// The fractions of the feet pulling and pushing, as running means.
void draw_pulling(const Figure& f, const cv::Rect& rect) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const std::size_t ns = f.ns;
  const int N = f.N;
  const double T = f.T, tb = f.tb, te = f.te;
  const Units& u = f.u;
  std::vector<double> pull(ns), push(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    int kp = 0, kq = 0;
    for (int n = 0; n < N; ++n) {
      const FootState st = foot_state(r, n, i);
      kp += st == FootState::pull;
      kq += st == FootState::push;
    }
    pull[i] = double(kp) / N;
    push[i] = double(kq) / N;
  }
  const Axes ax = make_axes(rect, {tb, te}, {-0.02, 1.02});
  draw_axes(img, ax, f.tl, "fraction of feet",
            "fraction of the feet pulling and pushing (mean over " +
                (u.physical() ? fmt_num(T, 2) + " s)" : std::string("1 time unit)")));
  plot_line(img, ax, r.t, moving_mean(r.t, push, 1.0 * T), foot_state_color(FootState::push), 2);
  plot_line(img, ax, r.t, moving_mean(r.t, pull, 1.0 * T), foot_state_color(FootState::pull), 2);
  draw_legend(
      img, ax,
      {{"pushing", foot_state_color(FootState::push)}, {"pulling", foot_state_color(FootState::pull)}});
}

/// The order parameter against time, its running mean and its mean over the metric window.
void draw_order(const Figure& f, const cv::Rect& rect) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const std::size_t ns = f.ns;
  const int N = f.N;
  const double T = f.T, tb = f.tb, te = f.te;
  const Units& u = f.u;
  std::vector<double> p(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    std::vector<double> ang(static_cast<std::size_t>(N));
    for (int n = 0; n < N; ++n) ang[std::size_t(n)] = r.theta[std::size_t(n)][i];
    p[i] = order_parameter(ang, kPi / 50);
  }
  const double m0 = te >= 100.0 * T ? 80.0 * T : tb + 0.8 * (te - tb);
  double sum = 0;
  int cnt = 0;
  for (std::size_t i = first_at(r.t, m0); i < ns; ++i)
    if (std::isfinite(p[i])) sum += p[i], ++cnt;
  const double pm = cnt ? sum / cnt : kNaN;
  const Axes ax = make_axes(rect, {tb, te}, {0.0, 1.5});
  draw_axes(img, ax, f.tl, "$p$",
            "order parameter $p(t)$; mean over [" + fmt_num(m0, 3) + ", " + fmt_num(te, 3) +
                "] = " + (cnt ? fmt_num(pm, 3) : std::string("nan")),
            {}, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
  plot_line(img, ax, r.t, p, cv::Scalar(225, 200, 175), 1);
  plot_line(img, ax, r.t, moving_mean(r.t, p, 5.0 * T), kBlue, 2);
  if (cnt) plot_line(img, ax, {m0, te}, {pm, pm}, kRed, 2);
  draw_legend(
      img, ax,
      {{"$p(t)$", cv::Scalar(225, 200, 175)},
       {u.physical() ? "running mean over " + fmt_num(5 * T, 2) + " s" : std::string("5-unit running mean"),
        kBlue},
       {"mean over [" + fmt_num(m0, 3) + ", " + fmt_num(te, 3) + "]", kRed}},
      0);
}

/// The spectrum of y over the second half of the run.
void draw_spectrum(const Figure& f, const cv::Rect& rect) {
  cv::Mat& img = f.img;
  const double T = f.T;
  const Units& u = f.u;
  Spectrum s = y_spectrum(f.r0);
  for (double& fq : s.freq) fq /= T;
  for (double& v : s.amp) v *= u.L;
  s.t0 *= T, s.t1 *= T;
  std::string ttl = "spectrum of $y$, $t$ in [" + fmt_num(s.t0, 3) + ", " + fmt_num(s.t1, 3) + "]";
  if (s.freq.empty()) {
    const Axes ax = make_axes(rect, {0, 1}, {0, 1});
    draw_axes(img, ax, u.label("frequency $f$", 'f'), "$|Y(f)|$ / peak", ttl + ": too few samples");
    return;
  }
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
  const double fmax = std::min(
      s.freq.back(),
      std::max({1.4 * s.freq[kmax], 1.5 * s.freq[kp], s.freq[std::min<std::size_t>(s.freq.size() - 1, 9)]}));
  const Axes ax = make_axes(rect, {0.0, fmax}, {0.0, 1.08});
  draw_axes(img, ax, u.physical() ? "frequency $f$ (Hz)" : "frequency $f$ (1 / time)", "$|Y(f)|$ / peak",
            ttl + ": peak $f$ = " + fmt_num(s.freq[kp], 3) + ", amplitude " + fmt_num(peak, 3) +
                (u.physical() ? " " + u.len : std::string()));
  std::vector<double> fr{0.0}, m{0.0};
  fr.insert(fr.end(), s.freq.begin(), s.freq.end());
  for (double v : s.amp) m.push_back(peak > 0 ? v / peak : 0.0);
  plot_line(img, ax, fr, m, kBlue, 1);
  plot_dots(img, ax, {s.freq[kp]}, {1.0}, kRed, 4);
}

/// The foot angles on the unit circle at one time, and the foot colours.
void draw_circle(const Figure& f, const cv::Rect& rect) {
  const RunData& r = f.r;
  cv::Mat& img = f.img;
  const std::size_t ns = f.ns;
  const int N = f.N;
  const double T = f.T, tb = f.tb, te = f.te;
  const Units& u = f.u;
  const cv::Rect pr = rect;
  const double ts = te >= 50.0 * T && tb <= 50.0 * T ? 50.0 * T : 0.5 * (tb + te);
  const std::size_t i = std::min(ns - 1, first_at(r.t, ts));
  double tmax = 0;
  for (const auto& th : r.theta)
    for (double v : th)
      if (std::isfinite(v)) tmax = std::max(tmax, std::abs(v));
  if (tmax == 0) tmax = 1;
  const int side = pr.height;
  const cv::Point c(pr.x + side / 2 + 10, pr.y + side / 2);
  const int rad = side / 2 - 18;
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
    cv::circle(img, q, 6, f.foot_color(n), cv::FILLED, cv::LINE_AA);
    cv::circle(img, q, 6, kBlack, 1, cv::LINE_AA);
    if (N <= 20) {  // the foot's number just outside the circle (feet in one cluster fan out)
      int same = 0;
      for (int m = 0; m < n; ++m) {
        const double o = r.theta[std::size_t(m)][i];
        same += std::isfinite(o) && std::abs(o - th) * kPi / tmax < 0.12;
      }
      const double rr = rad + 12 + 11 * same;
      draw_text(img, foot_name(n),
                {int(std::lround(c.x + rr * std::cos(phi))), int(std::lround(c.y - rr * std::sin(phi)))},
                0.38, 0, 0);
    }
  }
  draw_text(img,
            "foot angles on the unit circle at $t$ = " + fmt_num(r.t[i], 4) + (u.physical() ? " s" : "") +
                ", $p$ = " + fmt_num(order_parameter(ang, kPi / 50), 3),
            {pr.x + pr.width / 2, pr.y - 6}, kLabelScale, 0, 1);
  const int kx = c.x + rad + 78;
  draw_text(img, "$phi_n = pi theta_n / theta_{max}$", {kx, pr.y + 8}, kTickScale, -1, -1);
  draw_text(img, "$theta_{max}$ = " + fmt_num(tmax, 3) + " rad (whole run)", {kx, pr.y + 28}, kTickScale, -1,
            -1);
  draw_text(img, "foot colours (all panels):", {kx, pr.y + 50}, kTickScale, -1, -1);
  const int rows = std::max(1, (pr.height - 78) / 16);
  if (N <= 2 * rows && N <= 20) {
    for (int n = 0; n < N; ++n) {
      const int cc = n / rows, row = n % rows;
      const cv::Point at(kx + cc * 90, pr.y + 78 + row * 16);
      cv::line(img, {at.x, at.y}, {at.x + 18, at.y}, f.foot_color(n), 3, cv::LINE_AA);
      draw_text(img, "foot " + foot_name(n), {at.x + 24, at.y}, kTickScale, -1, 0);
    }
  } else {  // many feet: a hue ramp from foot 1 to foot N
    const int w = pr.x + pr.width - kx - 20;
    for (int k = 0; k < w; ++k)
      cv::line(img, {kx + k, pr.y + 74}, {kx + k, pr.y + 88},
               f.foot_color(int(std::lround(double(k) / (w - 1) * (N - 1)))), 1);
    draw_text(img, "foot 1", {kx, pr.y + 94}, kTickScale, -1, -1);
    draw_text(img, "foot " + std::to_string(N), {kx + w, pr.y + 94}, kTickScale, 1, -1);
  }
}

}  // namespace

cv::Mat run_figure(const RunData& r0, const Units& u) {
  const RunData r = in_units(r0, u);
  const double T = u.T;  // the time windows below are in model time units
  const std::size_t ns = r.samples();
  const int N = r.feet;
  const double tb = r.t.front(), te = r.t.back();
  const auto panels = run_figure_panels(r);
  const int half_w = 520, left = 86, right = 24, top = 34, bottom = 52;
  const int cell_w = left + half_w + right, full_w = 2 * cell_w - left - right;
  const std::string head = "Run " + r.label + (r.status.empty() ? "" : " (" + r.status + ")");
  std::vector<std::string> title{head};
  for (auto& l : wrap_text(r.params, ", ", kTitleScale, 2 * cell_w - 24)) title.push_back(l);
  const int line_h = text_box("Ag", kTitleScale).height + 8;
  const int title_h = 10 + int(title.size()) * line_h + line_h;  // + the key row

  // the snapshots: the body at sn.count times, each in its own inset centred on it, equal scales
  Snapshots sn;
  for (int k = 0; k < sn.count; ++k)
    sn.at.push_back(std::min(ns - 1, first_at(r.t, tb + (te - tb) * k / (sn.count - 1))));
  const double D = std::max(r.body_length, 0.0);
  sn.win_w = std::max(D + 2 * r.l_max + 1.0, 4.0);
  sn.win_below = r.l_max + 0.5, sn.win_above = std::max(0.16 * D, 0.5) + 0.5;
  sn.inset_w = (full_w - (sn.count - 1) * sn.gap) / sn.count;
  sn.scale = sn.inset_w / sn.win_w;
  const int strip_h = std::clamp(int(std::lround((sn.win_below + sn.win_above) * sn.scale)), 100, 260);
  const int raster_h = std::clamp(14 * N, 120, 420);

  // rows: a full-width panel takes a row of its own, half panels pair up
  struct Slot {
    std::string id;
    cv::Rect r;
  };
  std::vector<Slot> slots;
  int y = title_h, col = 0;
  auto height_of = [&](const std::string& id) {
    return id == "snapshots" ? strip_h : id == "raster" || id == "raster-end" ? raster_h : 210;
  };
  for (const auto& id : panels) {
    const bool full = id == "snapshots" || id == "raster" || id == "raster-end";
    if (full && col == 1) y += top + 210 + bottom, col = 0;
    const int h = height_of(id);
    if (id == "snapshots") y += 22;  // room for the row's own title above the insets' titles
    if (full) {
      slots.push_back({id, {5 + left, y + top, full_w, h}});
      y += top + h + bottom;
    } else {
      slots.push_back({id, {5 + col * cell_w + left, y + top, half_w, h}});
      if (col == 1) y += top + h + bottom;
      col ^= 1;
    }
  }
  if (col == 1) y += top + 210 + bottom;
  cv::Mat img(cv::Size(2 * cell_w + 10, y + 6), CV_8UC3, kWhite);
  draw_title(img, title);
  draw_legend_row(img, title_h - line_h + 2,
                  {{"push", foot_state_color(FootState::push)},
                   {"pull", foot_state_color(FootState::pull)},
                   {"detached", cv::Scalar(170, 170, 170)},
                   {"body", cv::Scalar(90, 140, 230)}});
  const double w0 = std::max(tb, te - 5.0 * T);
  const std::size_t a = first_at(r.t, w0);
  const Figure f{r0,
                 r,
                 u,
                 img,
                 T,
                 ns,
                 a,
                 N,
                 tb,
                 te,
                 N <= 10,
                 u.label("$t$", 'T'),
                 ", $t$ in [" + fmt_num(r.t[a], 3) + ", " + fmt_num(te, 3) + "]"};
  for (const Slot& sl : slots) {
    const std::string& id = sl.id;
    if (id == "snapshots")
      draw_snapshots(f, sl.r, sn);
    else if (id == "path")
      draw_path(f, sl.r);
    else if (id == "tilt")
      draw_tilt(f, sl.r);
    else if (id == "angles" || id == "lengths" || id == "forces")
      draw_foot_series(f, sl.r, id);
    else if (id == "raster" || id == "raster-end")
      draw_state_raster(f, sl.r, id);
    else if (id == "pulling")
      draw_pulling(f, sl.r);
    else if (id == "order")
      draw_order(f, sl.r);
    else if (id == "spectrum")
      draw_spectrum(f, sl.r);
    else if (id == "circle")
      draw_circle(f, sl.r);
  }
  return img;
}

}  // namespace podia::render
