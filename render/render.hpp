#pragma once
/// podia::render — figures and movies drawn from podia's output folders alone.
/// Every function returns the paths it wrote and throws std::runtime_error with a one-line
/// message (naming the file, and the line for a malformed CSV row) on bad input. Images are
/// written to a temporary name and renamed into place once complete.
#include <string>
#include <vector>

namespace podia::render {

/// A `podia sweep` folder (results.csv, cells.csv, sweep.json). Writes what applies:
///  - grid, two axes: phase_p.png, phase_bounce.png, cost_locomotion.png;
///  - grid, one axis: sweep_1d.png (gait fractions, p, speed, costs vs the axis);
///  - montecarlo: robustness.png (failure rate, p, x-displacement, mean height vs noise).
/// A grid of three or more axes gets nothing (an empty list).
std::vector<std::string> render_sweep_dir(const std::string& dir);

/// A `podia simulate` folder (trajectory.csv, events.csv, run.json): run.png, and with `movie`
/// run.mp4 (or run.avi when H.264 is unavailable) of at most `max_frames` frames. `units`: "model"
/// (the default) or "asterias" (run.png's lengths, times and forces in mm, s and mN from the
/// paper's Table 1, docs/model.md "Physical units"; the movie stays in model units).
std::vector<std::string> render_run_dir(const std::string& dir, bool movie, int max_frames = 2000,
                                        const std::string& units = "model");

}  // namespace podia::render
