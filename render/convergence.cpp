#include "render/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "render/plot.hpp"

namespace podia::render {

cv::Mat convergence_figure(const ConvergencePlot& c) {
  const std::vector<std::string> title = wrap_text(c.title, " ", kTitleScale, 560);
  const PanelLayout lay = panel_layout(1, 1, {560, 380}, int(title.size()));
  cv::Mat img(lay.image, CV_8UC3, kWhite);
  draw_title(img, title);
  // log10 of every positive value; the axes' numbers are decades
  auto logs = [](const std::vector<double>& v) {
    std::vector<double> out;
    for (double x : v) out.push_back(x > 0 ? std::log10(x) : std::nan(""));
    return out;
  };
  const std::vector<double> lx = logs(c.dt), ex = logs(c.err_x), ey = logs(c.err_y);
  std::vector<double> fit;
  for (double x : lx) fit.push_back(c.intercept + c.slope * x);
  std::vector<double> all = ex;
  all.insert(all.end(), ey.begin(), ey.end());
  all.insert(all.end(), fit.begin(), fit.end());
  if (c.tol > 0) all.push_back(std::log10(c.tol));
  const cv::Vec2d xr = auto_range(lx, 0.08), yr = auto_range(all, 0.08);
  Axes ax{lay.plots[0], xr[0], xr[1], yr[0], yr[1]};
  draw_axes(img, ax, "$log_{10} Delta t$", "$log_{10}$ max error over the samples", "");
  const cv::Scalar kx{180, 110, 30}, ky{40, 40, 200}, kfit{90, 90, 90}, ktol{60, 150, 40};
  if (c.tol > 0) {
    const double lt = std::log10(c.tol);
    plot_line(img, ax, {xr[0], xr[1]}, {lt, lt}, ktol, 1);
  }
  plot_line(img, ax, lx, fit, kfit, 2);
  plot_line(img, ax, lx, ex, kx, 1);
  plot_dots(img, ax, lx, ex, kx, 4);
  plot_line(img, ax, lx, ey, ky, 1);
  plot_dots(img, ax, lx, ey, ky, 4);
  std::vector<LegendItem> items = {
      {"x", kx, true}, {"y", ky, true}, {"fit: order " + fmt_num(c.slope, 3), kfit}};
  if (c.tol > 0) items.push_back({"tol " + fmt_num(c.tol, 3), ktol});
  draw_legend(img, ax, items, 0);
  return img;
}

std::string convergence_png(const ConvergencePlot& c) {
  std::vector<uchar> buf;
  if (!cv::imencode(".png", convergence_figure(c), buf))
    throw std::runtime_error("convergence.png: PNG encoding failed");
  return std::string(reinterpret_cast<const char*>(buf.data()), buf.size());
}

}  // namespace podia::render
