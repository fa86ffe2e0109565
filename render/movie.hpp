#pragma once
/// A side-view movie of one run: terrain, the body as a sea-star silhouette tilted by beta, each
/// foot a line from its body point P_n to its ground point G_n (blue pushing, red pulling, a grey
/// stub when detached), time and speed stamped, the camera following the body.
#include <opencv2/core.hpp>
#include <string>

#include "render/run_data.hpp"

namespace podia::render {

struct MovieOptions {
  double fps = 25;        // video frames per second
  double speedup = 2;     // simulated time units per second of video
  int max_frames = 2000;  // the frame step is stretched so the whole run fits
  cv::Size size{960, 540};
};

/// Frame times: every speedup / fps time units (never finer than the samples), stretched to fit max_frames.
std::vector<double> movie_times(const RunData& r, const MovieOptions& o);
/// One frame at sample index i.
cv::Mat movie_frame(const RunData& r, std::size_t i, const MovieOptions& o);
/// Writes DIR/run.mp4 (H.264 'avc1' via FFMPEG), or DIR/run.avi (MJPG) when that cannot be
/// opened or does not read back; returns the path written. Throws when neither works.
std::string write_movie(const RunData& r, const MovieOptions& o);

}  // namespace podia::render
