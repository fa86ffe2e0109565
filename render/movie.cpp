#include "render/movie.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "io/io.hpp"
#include "render/plot.hpp"

namespace podia::render {

namespace fs = std::filesystem;

namespace {

const cv::Scalar kWater{242, 232, 214}, kSand{140, 188, 222}, kSandEdge{70, 120, 160};
const cv::Scalar kPush{200, 100, 20}, kPull{40, 40, 210}, kDetached{150, 150, 150};
const cv::Scalar kBody{70, 120, 235}, kBodyEdge{30, 60, 150}, kBump{150, 190, 255};

constexpr int kShift = 3;
constexpr double kOne = 1 << kShift;

struct Camera {
  double cx, cy, scale;  // world centre and px per unit
  cv::Size size;
  cv::Point2d px(double x, double y) const {
    return {size.width / 2.0 + (x - cx) * scale, size.height / 2.0 - (y - cy) * scale};
  }
  cv::Point sub(double x, double y) const {
    const cv::Point2d p = px(x, y);
    return {int(std::lround(std::clamp(p.x, -1e5, 1e5) * kOne)),
            int(std::lround(std::clamp(p.y, -1e5, 1e5) * kOne))};
  }
};

/// Mean speed over about one time unit centred on sample i (a stamp, not a measure).
double speed_at(const RunData& r, std::size_t i) {
  const std::size_t n = r.samples();
  std::size_t a = i, b = i;
  while (a > 0 && r.t[i] - r.t[a] < 0.5) --a;
  while (b + 1 < n && r.t[b] - r.t[i] < 0.5) ++b;
  return b > a ? (r.x[b] - r.x[a]) / (r.t[b] - r.t[a]) : 0.0;
}

}  // namespace

std::vector<double> movie_times(const RunData& r, const MovieOptions& o) {
  const double tb = r.t.front(), te = r.t.back();
  double step = o.speedup / o.fps;
  if (r.samples() > 1) step = std::max(step, (te - tb) / double(r.samples() - 1));
  const int cap = std::max(1, o.max_frames);
  if ((te - tb) / step + 1 > cap) step = cap > 1 ? (te - tb) / (cap - 1) : (te - tb) + 1;
  std::vector<double> out;
  for (int k = 0; k < cap; ++k) {
    const double t = tb + k * step;
    if (t > te + 1e-9 * std::max(1.0, std::abs(te))) break;
    out.push_back(t);
  }
  return out;
}

cv::Mat movie_frame(const RunData& r, std::size_t i, const MovieOptions& o) {
  const cv::Size S = o.size;
  cv::Mat img(S, CV_8UC3, kWater);
  const double D = std::max(r.body_length, 1.2);
  const double view_w = std::max(1.35 * D + 2 * r.l_max, 8.0);
  const double bx = r.x[i], by = r.y[i], beta = std::isfinite(r.beta[i]) ? r.beta[i] : 0.0;
  // Follow the body: x exactly, y smoothed over +-1 time unit so a bounce shows as the body
  // moving against a still ground, not the ground shaking. The body sits just below the middle.
  double ysum = 0;
  int ycount = 0;
  for (std::size_t k = i; k > 0 && r.t[i] - r.t[k - 1] <= 1.0; --k)
    if (std::isfinite(r.y[k - 1])) ysum += r.y[k - 1], ++ycount;
  for (std::size_t k = i; k < r.samples() && r.t[k] - r.t[i] <= 1.0; ++k)
    if (std::isfinite(r.y[k])) ysum += r.y[k], ++ycount;
  const double scale = S.width / view_w;
  const double ycam = ycount ? ysum / ycount : by;
  Camera cam{bx, ycam + 0.04 * S.height / scale, scale, S};
  const double x0 = bx - view_w / 2 - 1, x1 = bx + view_w / 2 + 1;

  // faint depth gradient in the water
  for (int y = 0; y < S.height; y += 4) {
    const double u = double(y) / S.height;
    cv::rectangle(img, cv::Rect(0, y, S.width, 4),
                  cv::Scalar(242 - 25 * (1 - u), 232 - 20 * (1 - u), 214 - 30 * (1 - u)), cv::FILLED);
  }
  // terrain
  std::vector<double> tx, ty;
  r.terrain.outline(x0, x1, S.width / 2, tx, ty);
  std::vector<cv::Point> ground;
  for (std::size_t k = 0; k < tx.size(); ++k) ground.push_back(cam.sub(tx[k], ty[k]));
  ground.push_back(cam.sub(x1, by - 1e4 / cam.scale));
  ground.push_back(cam.sub(x0, by - 1e4 / cam.scale));
  // clamp the far corners to the image so the polygon stays small
  for (auto& p : ground) p.y = std::min(p.y, int((S.height + 10) * kOne));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{ground}, kSand, cv::LINE_AA, kShift);
  ground.resize(tx.size());
  cv::polylines(img, ground, false, kSandEdge, 2, cv::LINE_AA, kShift);
  // feet (behind the body)
  const double c = std::cos(beta), s = std::sin(beta);
  const int foot_w = std::max(2, int(std::lround(0.07 * cam.scale)));
  for (int n = 0; n < r.feet; ++n) {
    const double d = r.offset(n);
    const double px = bx + d * c, py = by + d * s;
    const double th = r.theta[std::size_t(n)][i], l = r.l[std::size_t(n)][i];
    if (std::isfinite(l) && std::isfinite(th)) {
      const double gx = px + l * std::sin(th), gy = py - l * std::cos(th);
      const bool pull = r.direction * std::sin(th) > 0;  // the control law: a foot ahead pulls
      const cv::Scalar col = pull ? kPull : kPush;
      cv::line(img, cam.sub(px, py), cam.sub(gx, gy), col, foot_w, cv::LINE_AA, kShift);
      cv::circle(img, cam.sub(gx, gy), int(std::lround((foot_w + 1.5) * kOne)), col, cv::FILLED, cv::LINE_AA,
                 kShift);
    } else {
      const double a = std::isfinite(th) ? th : 0.0, stub = 0.35;
      cv::line(img, cam.sub(px, py), cam.sub(px + stub * std::sin(a), py - stub * std::cos(a)), kDetached,
               foot_w, cv::LINE_AA, kShift);
    }
  }

  // body: a smooth elongated dome on the body axis, tilted by beta
  {
    const double H = std::clamp(0.11 * D, 0.35, 1.3), under = 0.25 * H;
    std::vector<cv::Point> poly;
    const int m = 60;
    for (int k = 0; k <= m; ++k) {  // upper edge, tail to head
      const double u = -1.0 + 2.0 * k / m, e = std::sqrt(std::max(0.0, 1 - u * u));
      const double bxl = 0.5 * D * u, byl = H * std::pow(e, 1.3) * (1 - 0.08 * u);
      poly.push_back(cam.sub(bx + bxl * c - byl * s, by + bxl * s + byl * c));
    }
    for (int k = m; k >= 0; --k) {  // shallow underside
      const double u = -1.0 + 2.0 * k / m, e = std::sqrt(std::max(0.0, 1 - u * u));
      const double bxl = 0.5 * D * u, byl = -under * std::pow(e, 1.6);
      poly.push_back(cam.sub(bx + bxl * c - byl * s, by + bxl * s + byl * c));
    }
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, kBody, cv::LINE_AA, kShift);
    cv::polylines(img, poly, true, kBodyEdge, 2, cv::LINE_AA, kShift);
    // tubercles along the top: small light bumps
    const int bumps = std::max(3, int(D * 1.6));
    for (int k = 1; k < bumps; ++k) {
      const double u = -1.0 + 2.0 * k / bumps, e = std::sqrt(std::max(0.0, 1 - u * u));
      const double bxl = 0.5 * D * u, byl = 0.72 * H * std::pow(e, 1.3) * (1 - 0.08 * u);
      cv::circle(img, cam.sub(bx + bxl * c - byl * s, by + bxl * s + byl * c),
                 int(0.05 * cam.scale * kOne) + 8, kBump, cv::FILLED, cv::LINE_AA, kShift);
    }
    // body points on the axis
    for (int n = 0; n < r.feet; ++n) {
      const double d = r.offset(n);
      cv::circle(img, cam.sub(bx + d * c, by + d * s), 2 * int(kOne), kBodyEdge, cv::FILLED, cv::LINE_AA,
                 kShift);
    }
  }

  // a ruler along the bottom: a tick every unit of x, a label every 5, so motion reads even
  // though the camera follows the body
  {
    const int yr = S.height - 50;
    cv::line(img, {0, yr}, {S.width, yr}, kSandEdge, 1, cv::LINE_AA);
    for (double m = std::ceil(x0); m <= x1; m += 1.0) {
      const int xp = int(std::lround(cam.px(m, 0).x));
      const bool major = std::fmod(std::abs(m), 5.0) < 1e-9;
      cv::line(img, {xp, yr}, {xp, yr - (major ? 10 : 5)}, kSandEdge, 1, cv::LINE_AA);
      if (major) draw_text(img, fmt_num(m, 6), {xp, yr + 3}, kTickScale, 0, -1, kSandEdge);
    }
  }
  // stamps: time, speed, position; colour key
  const cv::Rect panel(10, 10, 250, 72);
  cv::Mat roi = img(panel);
  cv::Mat white(roi.size(), roi.type(), kWhite);
  cv::addWeighted(white, 0.75, roi, 0.25, 0, roi);
  draw_text(img, "t = " + fmt_num(r.t[i], 5), {20, 18}, kLabelScale, -1, -1);
  draw_text(img, "speed = " + fmt_num(speed_at(r, i), 3) + "   x = " + fmt_num(bx, 5), {20, 40}, kTickScale,
            -1, -1);
  draw_text(img, "$beta$ = " + fmt_num(beta, 3) + " rad", {20, 60}, kTickScale, -1, -1);
  const int kx = S.width - 150;
  cv::Mat roi2 = img(cv::Rect(kx - 10, 10, 150, 72));
  cv::Mat white2(roi2.size(), roi2.type(), kWhite);
  cv::addWeighted(white2, 0.75, roi2, 0.25, 0, roi2);
  const std::pair<const char*, cv::Scalar> key[] = {
      {"push", kPush}, {"pull", kPull}, {"detached", kDetached}};
  for (int k = 0; k < 3; ++k) {
    const int y = 24 + 20 * k;
    cv::line(img, {kx, y}, {kx + 24, y}, key[k].second, 4, cv::LINE_AA);
    draw_text(img, key[k].first, {kx + 32, y}, kTickScale, -1, 0);
  }
  draw_text(img, r.label + ": " + r.params, {12, S.height - 10}, kTickScale, -1, 1, cv::Scalar(40, 40, 40));
  return img;
}

namespace {

/// How many frames of `size` a movie file reads back with (0 when it does not open).
std::size_t frames_in(const std::string& path, int api, cv::Size size) {
  cv::VideoCapture cap(path, api);
  if (!cap.isOpened()) return 0;
  std::size_t frames = 0;
  cv::Mat f;
  while (cap.read(f) && f.size() == size) ++frames;
  return frames;
}

}  // namespace

std::string write_movie(const RunData& r, const MovieOptions& o) {
  if (o.size.width % 2 || o.size.height % 2) throw std::runtime_error("movie: frame size must be even");
  const auto times = movie_times(r, o);
  std::vector<std::size_t> idx;  // nearest sample at or after each frame time
  for (double t : times)
    idx.push_back(std::min(r.samples() - 1,
                           std::size_t(std::lower_bound(r.t.begin(), r.t.end(), t - 1e-9) - r.t.begin())));
  const fs::path dir(r.dir);
  struct Try {
    const char* name;
    int fourcc;
  };
  // MJPG .avi only where this OpenCV has no H.264 encoder (its writer does not open): never
  // after a write that failed, which is an error like any other output's
  const Try tries[] = {{"run.mp4", cv::VideoWriter::fourcc('a', 'v', 'c', '1')},
                       {"run.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G')}};
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // FFmpeg quiet (AV_LOG_QUIET): podia reports failures itself
  for (const auto& t : tries) {
    const fs::path final_path = dir / t.name;
    io::ForeignFile tmp(final_path);  // OpenCV writes it by name, inside podia's own new folder
    cv::VideoWriter w;
    if (!w.open(tmp.path().string(), cv::CAP_FFMPEG, t.fourcc, o.fps, o.size, true) || !w.isOpened()) {
      // a missing codec fails before the file is made; a writer that made it and then failed
      // is a failed write (a full disk), never a reason to try another format
      if (tmp.was_created())
        throw io::IoError(final_path, "writing the movie failed (the encoder could not write the start of " +
                                          tmp.path().string() +
                                          "; OpenCV gives no OS error); the old movie is kept");
      continue;
    }
    for (std::size_t k : idx) w.write(movie_frame(r, k, o));
    w.release();
    // OpenCV does not report a failed write: what reached the file is read back instead
    const std::size_t back = frames_in(tmp.path().string(), cv::CAP_FFMPEG, o.size);
    if (back != idx.size())
      throw io::IoError(final_path, "writing the movie failed (the encoder's writes did not all reach " +
                                        tmp.path().string() + ": " + std::to_string(tmp.size()) +
                                        " bytes, reading back " + std::to_string(back) + " of " +
                                        std::to_string(idx.size()) + " frames); the old movie is kept");
    tmp.commit();  // fsync, rename, fsync of the folder: each checked
    // the other container is a stale movie of an earlier run of this folder
    io::remove_file(dir / (std::string(t.name) == "run.mp4" ? "run.avi" : "run.mp4"));
    return final_path.string();
  }
  throw std::runtime_error((dir / "run.mp4").string() +
                           ": no video writer could be opened (avc1 .mp4 nor MJPG .avi)");
}

}  // namespace podia::render
