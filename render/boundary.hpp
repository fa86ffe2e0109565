#pragma once
/// boundary.png of a `podia boundary` folder (boundary.csv, boundary.json): each boundary kind
/// as a curve against the outer axis with its interval as a band; over a sweep's phase map
/// (phase_p, mean p on viridis, failed cells grey) of the same plane when `over` names one.
#include <string>
#include <vector>

namespace podia::render {

/// Draws DIR/boundary.png; returns the paths written. Throws std::runtime_error naming the file.
std::vector<std::string> render_boundary_dir(const std::string& dir, const std::string& over = "");

}  // namespace podia::render
