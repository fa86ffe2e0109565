#pragma once
/// Line-plot figures of a sweep: Monte Carlo robustness (four panels vs the noise level) and a
/// one-axis grid (fractions, p, speed, cost vs the axis). Each returns the image.
#include <opencv2/core.hpp>

#include "render/sweep.hpp"

namespace podia::render {

/// Failure rate, p, x-displacement and mean height vs the noise level: runs as jittered dots
/// (failed runs grey), mean +- std of the successful runs as a band.
cv::Mat robustness_figure(const Sweep& s);
/// Gait fractions, p, speed and costs against the single axis of a grid sweep.
cv::Mat line_sweep_figure(const Sweep& s);

}  // namespace podia::render
