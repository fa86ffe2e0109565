#pragma once
/// render/ as a module: libpodia_render.so holds podia::render (and OpenCV's imgproc, imgcodecs
/// and videoio behind it); the command opens it the first time it draws (render_stubs.cpp), so
/// `podia --version`, `keys` and a `--no-images` run never load OpenCV's image libraries.
#include <string>
#include <vector>

#include "render/convergence.hpp"

namespace podia::render {

struct ModuleApi {
  std::vector<std::string> (*render_sweep_dir)(const std::string& dir);
  std::vector<std::string> (*render_run_dir)(const std::string& dir, bool movie, int max_frames,
                                             const std::string& units);
  std::vector<std::string> (*render_boundary_dir)(const std::string& dir, const std::string& over);
  std::vector<std::string> (*render_phase_extras)(const std::string& dir);
  std::string (*convergence_png)(const ConvergencePlot& c);
};

inline constexpr const char* kModuleFile = "libpodia_render.so";
inline constexpr const char* kModuleEntry = "podia_render_entry";

}  // namespace podia::render
