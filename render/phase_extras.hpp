#pragma once
/// Two more maps of a two-axis phase sweep, drawn for `podia reproduce`:
///  - phase_gait.png: each cell's category, like the paper's Fig. 9: unstable (at least half
///    of its runs fail), else crawl or bounce, whichever most stable runs show;
///  - phase_fail.png: the fraction of each cell's runs that fail, so that a cell failing
///    1-49% of its runs is visible (the other maps draw it as a clean cell).
#include <string>
#include <vector>

namespace podia::render {

/// Reads DIR (a two-axis grid sweep) and writes both maps into it; returns their paths.
std::vector<std::string> render_phase_extras(const std::string& dir);

}  // namespace podia::render
