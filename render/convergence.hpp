#pragma once
/// `podia converge`'s figure: the max sample error against dt on log-log axes, with the
/// least-squares line whose slope is the observed order.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace podia::render {

struct ConvergencePlot {
  std::string title;
  std::vector<double> dt;           ///< the ladder
  std::vector<double> err_x;        ///< max |x - x_ref| over the samples, one per dt
  std::vector<double> err_y;        ///< max |y - y_ref|
  double slope = 0, intercept = 0;  ///< log10(max(err_x, err_y)) = intercept + slope log10(dt)
  double tol = 0;                   ///< a tolerance to mark (drawn when > 0)
};

/// The figure as an image.
cv::Mat convergence_figure(const ConvergencePlot& c);
/// The figure encoded as PNG bytes (for an io::AtomicFile: it appears whole or not at all).
std::string convergence_png(const ConvergencePlot& c);

}  // namespace podia::render
