#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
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

namespace {

// ---- markup: "$...$" spans are math (Greek names drawn as glyphs, _sub and ^sup) ----------------

/// A Greek letter or sign as polylines in units of the font's x-height, origin at the baseline,
/// y up; `advance` is its width (side bearings added by the caller).
struct Glyph {
  std::vector<std::vector<cv::Point2d>> strokes;
  double advance = 0.8;
};

std::vector<cv::Point2d> arc(double cx, double cy, double rx, double ry, double a0, double a1, int n = 24) {
  std::vector<cv::Point2d> p;
  for (int k = 0; k <= n; ++k) {
    const double a = (a0 + (a1 - a0) * k / n) * std::numbers::pi / 180.0;
    p.push_back({cx + rx * std::cos(a), cy + ry * std::sin(a)});
  }
  return p;
}

const Glyph* glyph_of(const std::string& name) {
  static const std::vector<std::pair<std::string, Glyph>> table = [] {
    std::vector<std::pair<std::string, Glyph>> t;
    {
      Glyph g;  // alpha: an open loop with a tail
      auto loop = arc(0.36, 0.5, 0.34, 0.5, 30, 330);
      g.strokes.push_back(loop);
      g.strokes.push_back({loop.front(), {0.72, 0.95}});
      g.strokes.push_back({loop.back(), {0.62, 0.12}, {0.82, 0.0}});
      g.advance = 0.85;
      t.push_back({"alpha", g});
    }
    {
      Glyph g;  // beta: a stem with two bowls
      g.strokes.push_back({{0.1, -0.5}, {0.1, 1.12}});
      auto up = arc(0.34, 1.12, 0.24, 0.3, 180, -90);
      auto low = arc(0.36, 0.42, 0.3, 0.4, 90, -140);
      up.insert(up.end(), low.begin(), low.end());
      g.strokes.push_back(up);
      g.advance = 0.72;
      t.push_back({"beta", g});
    }
    {
      Glyph g;  // gamma
      g.strokes.push_back({{0.0, 0.78}, {0.08, 0.95}, {0.2, 1.0}, {0.32, 0.85}, {0.48, 0.05}});
      g.strokes.push_back(
          {{0.84, 1.0}, {0.48, 0.05}, {0.41, -0.28}, {0.48, -0.48}, {0.56, -0.28}, {0.48, 0.05}});
      g.advance = 0.86;
      t.push_back({"gamma", g});
    }
    {
      Glyph g;  // Delta
      g.strokes.push_back({{0.0, 0.0}, {0.52, 1.45}, {1.04, 0.0}, {0.0, 0.0}});
      g.advance = 1.04;
      t.push_back({"Delta", g});
    }
    {
      Glyph g;  // theta
      g.strokes.push_back(arc(0.33, 0.72, 0.31, 0.72, 0, 360, 36));
      g.strokes.push_back({{0.03, 0.72}, {0.63, 0.72}});
      g.advance = 0.66;
      t.push_back({"theta", g});
    }
    {
      Glyph g;  // phi
      g.strokes.push_back(arc(0.42, 0.5, 0.4, 0.48, 0, 360, 36));
      g.strokes.push_back({{0.42, -0.5}, {0.42, 1.42}});
      g.advance = 0.84;
      t.push_back({"phi", g});
    }
    {
      Glyph g;  // lambda
      g.strokes.push_back({{0.08, 1.45}, {0.25, 1.42}, {0.82, 0.0}});
      g.strokes.push_back({{0.5, 0.78}, {0.04, 0.0}});
      g.advance = 0.84;
      t.push_back({"lambda", g});
    }
    {
      Glyph g;  // mu
      g.strokes.push_back({{0.1, -0.5}, {0.1, 1.0}});
      auto cup = arc(0.35, 0.35, 0.25, 0.35, 180, 360);
      cup.push_back({0.6, 1.0});
      g.strokes.push_back(cup);
      g.strokes.push_back({{0.6, 0.35}, {0.62, 0.06}, {0.74, 0.0}});
      g.advance = 0.76;
      t.push_back({"mu", g});
    }
    {
      Glyph g;  // pi
      g.strokes.push_back({{0.0, 0.88}, {0.14, 1.0}, {0.92, 1.0}});
      g.strokes.push_back({{0.3, 1.0}, {0.27, 0.45}, {0.16, 0.0}});
      g.strokes.push_back({{0.66, 1.0}, {0.65, 0.18}, {0.73, 0.0}, {0.86, 0.08}});
      g.advance = 0.92;
      t.push_back({"pi", g});
    }
    {
      Glyph g;  // plus-minus
      g.strokes.push_back({{0.42, 0.4}, {0.42, 1.2}});
      g.strokes.push_back({{0.02, 0.8}, {0.82, 0.8}});
      g.strokes.push_back({{0.02, 0.12}, {0.82, 0.12}});
      g.advance = 0.84;
      t.push_back({"pm", g});
    }
    {
      Glyph g;  // times
      g.strokes.push_back({{0.08, 0.2}, {0.68, 0.85}});
      g.strokes.push_back({{0.08, 0.85}, {0.68, 0.2}});
      g.advance = 0.76;
      t.push_back({"times", g});
    }
    return t;
  }();
  for (const auto& [n, g] : table)
    if (n == name) return &g;
  return nullptr;
}

/// One run of markup: text or a glyph, at a level (0 normal, -1 subscript, +1 superscript).
struct Piece {
  std::string text;
  const Glyph* glyph = nullptr;
  int level = 0;
  bool thin = false;  // a thin space
};

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_alnum(char c) { return is_alpha(c) || (c >= '0' && c <= '9'); }

/// Math text (between $ signs) into pieces: Greek names whole words, _x / _{xy} / ^{xy} levels.
void parse_math(const std::string& m, int level, std::vector<Piece>& out) {
  std::size_t i = 0;
  while (i < m.size()) {
    const char c = m[i];
    if ((c == '_' || c == '^') && i + 1 < m.size()) {
      const int lv = c == '_' ? -1 : 1;
      std::string arg;
      if (m[i + 1] == '{') {
        const std::size_t e = m.find('}', i + 2);
        arg = m.substr(i + 2, (e == std::string::npos ? m.size() : e) - (i + 2));
        i = e == std::string::npos ? m.size() : e + 1;
      } else {
        std::size_t e = i + 1;
        while (e < m.size() && is_alnum(m[e])) ++e;
        arg = m.substr(i + 1, e - i - 1);
        i = e;
      }
      parse_math(arg, lv, out);
      continue;
    }
    if (is_alpha(c)) {
      std::size_t e = i;
      while (e < m.size() && is_alpha(m[e])) ++e;
      const std::string w = m.substr(i, e - i);
      if (const Glyph* g = glyph_of(w))
        out.push_back({"", g, level});
      else
        out.push_back({w, nullptr, level});
      i = e;
      continue;
    }
    if (c == ' ') {  // spaces in math are thin (as in TeX, where they would be none)
      std::size_t e = i;
      while (e < m.size() && m[e] == ' ') ++e;
      out.push_back({"", nullptr, level, true});
      i = e;
      continue;
    }
    std::size_t e = i;
    while (e < m.size() && !is_alpha(m[e]) && m[e] != '_' && m[e] != '^' && m[e] != ' ') ++e;
    out.push_back({m.substr(i, e - i), nullptr, level});
    i = e;
  }
}

std::vector<Piece> parse_markup(const std::string& s) {
  std::vector<Piece> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t d = s.find('$', i);
    if (d == std::string::npos) {
      out.push_back({s.substr(i), nullptr, 0});
      break;
    }
    if (d > i) out.push_back({s.substr(i, d - i), nullptr, 0});
    const std::size_t e = s.find('$', d + 1);
    parse_math(s.substr(d + 1, (e == std::string::npos ? s.size() : e) - d - 1), 0, out);
    i = e == std::string::npos ? s.size() : e + 1;
  }
  return out;
}

constexpr double kSubScale = 0.72;

double piece_scale(const Piece& p, double scale) { return p.level == 0 ? scale : scale * kSubScale; }

/// x-height of the font at `scale`, in pixels.
double x_height(double scale) {
  int base = 0;
  return 0.66 * cv::getTextSize("X", kFont, scale, 1, &base).height;
}

double piece_width(const Piece& p, double scale) {
  const double s = piece_scale(p, scale);
  if (p.thin) return 0.4 * x_height(s);
  if (p.glyph) return (p.glyph->advance + 0.3) * x_height(s);
  int base = 0;
  return cv::getTextSize(p.text, kFont, s, 1, &base).width;
}

/// Baseline shift of a piece, pixels down.
double piece_shift(const Piece& p, double scale) {
  const double xh = x_height(scale);
  return p.level < 0 ? 0.45 * xh : p.level > 0 ? -0.75 * xh : 0.0;
}

}  // namespace

std::string plain_text(const std::string& s) {
  if (s.find('$') == std::string::npos) return s;
  std::string o;
  for (const Piece& p : parse_markup(s)) {
    if (p.glyph) {
      for (const char* n :
           {"alpha", "beta", "gamma", "Delta", "theta", "phi", "lambda", "mu", "pi", "pm", "times"})
        if (glyph_of(n) == p.glyph) o += n;
    } else {
      o += p.thin ? " " : p.level < 0 ? "_" + p.text : p.level > 0 ? "^" + p.text : p.text;
    }
  }
  return o;
}

cv::Size text_box(const std::string& s, double scale) {
  int base = 0;
  if (s.find('$') == std::string::npos) {
    const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
    return {sz.width, sz.height + base};
  }
  const cv::Size sz = cv::getTextSize("X", kFont, scale, 1, &base);
  double w = 0;
  for (const Piece& p : parse_markup(s)) w += piece_width(p, scale);
  return {int(std::ceil(w)), sz.height + base};
}

void draw_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int ha, int va,
               const cv::Scalar& color) {
  int base = 0;
  const bool markup = s.find('$') != std::string::npos;
  cv::Size sz = cv::getTextSize(markup ? std::string("X") : s, kFont, scale, 1, &base);
  if (markup) sz.width = text_box(s, scale).width;
  int x = at.x - (ha < 0 ? 0 : ha == 0 ? sz.width / 2 : sz.width);
  const int total = sz.height + base;
  int top = at.y - (va < 0 ? 0 : va == 0 ? total / 2 : total);
  if (!markup) {
    cv::putText(img, s, {x, top + sz.height}, kFont, scale, color, 1, cv::LINE_AA);
    return;
  }
  const double baseline = top + sz.height;
  double cx = x;
  for (const Piece& p : parse_markup(s)) {
    const double ps = piece_scale(p, scale), dy = piece_shift(p, scale);
    if (p.glyph) {
      const double xh = x_height(ps);
      // the stroke weight of the Hershey duplex font: two passes half a pixel apart at larger sizes
      const int passes = ps >= 0.5 ? 2 : 1;
      for (int k = 0; k < passes; ++k)
        for (const auto& st : p.glyph->strokes) {
          std::vector<cv::Point> pts;
          for (const auto& q : st)
            pts.push_back({int(std::lround((cx + (0.15 + q.x) * xh + 0.6 * k) * kOne)),
                           int(std::lround((baseline + dy - q.y * xh) * kOne))});
          cv::polylines(img, pts, false, color, 1, cv::LINE_AA, kShift);
        }
    } else if (!p.text.empty()) {
      cv::putText(img, p.text, {int(std::lround(cx)), int(std::lround(baseline + dy))}, kFont, ps, color, 1,
                  cv::LINE_AA);
    }
    cx += piece_width(p, scale);
  }
}

void draw_text_up(cv::Mat& img, const std::string& s, cv::Point centre, double scale,
                  const cv::Scalar& color) {
  const cv::Size box = text_box(s, scale);
  const int pad = 2 + int(std::ceil(x_height(scale)));  // room for subscripts and descenders
  cv::Mat tile(box.height + 2 * pad, box.width + 4, img.type(), kWhite);
  draw_text(tile, s, {2, pad}, scale, -1, -1, color);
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
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw * (1 - 1e-9)) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) t.push_back(k * step);
  return t;
}

std::vector<double> pi_ticks(double lo, double hi, int max_count) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double pi = std::numbers::pi;
  const double raw = (hi - lo) / std::max(1, max_count);
  double step = 0;
  for (double d : {1.0 / 36, 1.0 / 24, 1.0 / 12, 1.0 / 6, 1.0 / 4, 1.0 / 3, 1.0 / 2, 1.0, 2.0, 4.0, 8.0})
    if (d * pi >= raw * (1 - 1e-9)) {
      step = d * pi;
      break;
    }
  if (step == 0) return nice_ticks(lo, hi, max_count);
  std::vector<double> t;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) t.push_back(k * step);
  return t;
}

std::string pi_label(double v) {
  const double q = v / std::numbers::pi * 72.0;  // multiples of pi/72 cover every pi_ticks step
  const long k = std::lround(q);
  if (std::abs(q - double(k)) > 1e-6 * std::max(1.0, std::abs(q))) return fmt_num(v);
  if (k == 0) return "0";
  const long g = std::gcd(std::labs(k), 72L);
  const long num = std::labs(k) / g, den = 72 / g;
  std::string s;
  if (k < 0) s.push_back('-');
  s.push_back('$');
  if (num != 1) s.append(std::to_string(num));
  s.append("pi");
  if (den != 1) {
    s.push_back('/');
    s.append(std::to_string(den));
  }
  s.push_back('$');
  return s;
}

std::string tick_label(double v, bool pi) { return pi ? pi_label(v) : fmt_num(v); }

std::string axis_symbol(const std::string& name) {
  static const std::pair<const char*, const char*> map[] = {
      {"mg", "$mg$"},
      {"fmax", "$F_{max}$"},
      {"gamma", "$gamma$"},
      {"dtheta", "$Delta theta$ (rad)"},
      {"theta0_std", "std of $theta_n(0)$ / $theta_{max}$"},
      {"fmax_std", "std of $F_{max}$ per foot"},
      {"feet", "$N$ (feet)"},
      {"spacing", "$d$"},
      {"l_min", "$l_{min}$"},
      {"l_max", "$l_{max}$"},
      {"kp", "$k_p$"},
      {"cx", "$c_x$"},
      {"cy", "$c_y$"},
      {"cb", "$c_beta$"},
      {"tau", "$tau$"},
      {"bias", "push / pull bias $b$"},
      {"incline", "incline $alpha$ (deg)"},
      {"wave_amplitude", "wave amplitude"},
      {"wave_length", "wavelength $lambda$"},
      {"rough_rms", "rough RMS height"},
      {"stair_height", "stair height $h$"},
      {"stair_width", "stair width $w$"},
  };
  for (const auto& [k, v] : map)
    if (name == k) return v;
  return name;
}

bool is_angle_axis(const std::string& name) { return name == "dtheta"; }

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
  if (n <= 10) return tab10(k);
  // Hue around the wheel at fixed, fairly dark lightness: a smooth sweep for many series
  // (neighbouring feet get neighbouring hues; the run figure draws those as rasters).
  const double h = n <= 1 ? 0.0 : 300.0 * k / std::max(1, n - 1);  // red .. magenta, never wraps
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h / 2.0, 220, 200)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

cv::Scalar tab10(int k) {
  // matplotlib's tab10 (Tableau 10), BGR
  static const cv::Scalar t[10] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                   {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                                   {34, 189, 188},  {207, 190, 23}};
  return t[((k % 10) + 10) % 10];
}

void draw_axes(cv::Mat& img, const Axes& ax, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, std::vector<double> xticks, std::vector<double> yticks) {
  const cv::Rect r = ax.r;
  if (xticks.empty())
    xticks = ax.xpi ? pi_ticks(ax.x0, ax.x1, std::max(2, r.width / 90))
                    : nice_ticks(ax.x0, ax.x1, std::max(2, r.width / 90));
  if (yticks.empty())
    yticks = ax.ypi ? pi_ticks(ax.y0, ax.y1, std::max(2, r.height / 45))
                    : nice_ticks(ax.y0, ax.y1, std::max(2, r.height / 45));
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
    if (!ax.xtick_labels) continue;
    const std::string s = tick_label(t, ax.xpi);
    draw_text(img, s, {x, r.y + r.height + tick + 3}, kTickScale, 0, -1);
    lab_h = std::max(lab_h, text_box(s, kTickScale).height);
  }
  int lab_w = 0;
  for (double t : yticks) {
    const int y = int(std::lround(ax.py(t)));
    if (y < r.y - 1 || y > r.y + r.height + 1) continue;
    cv::line(img, {r.x - tick, y}, {r.x, y}, kBlack, 1);
    const std::string s = tick_label(t, ax.ypi);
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
