// The command's podia::render functions: each opens libpodia_render.so (once) and calls the
// module's own. Without the module a command that draws fails with one line naming it;
// --no-images runs never get here.
#include <stdexcept>

#include "apps/render_api.hpp"
#include "backend/module.hpp"
#include "render/boundary.hpp"
#include "render/phase_extras.hpp"
#include "render/render.hpp"

namespace podia::render {
namespace {

const ModuleApi& api() {
  std::string why;
  auto* a = static_cast<const ModuleApi*>(module::open(kModuleFile, kModuleEntry, &why));
  if (!a)
    throw std::runtime_error("images: the render module (" + std::string(kModuleFile) + ") " + why +
                             " (--no-images runs without it)");
  return *a;
}

}  // namespace

std::vector<std::string> render_sweep_dir(const std::string& dir) { return api().render_sweep_dir(dir); }
std::vector<std::string> render_run_dir(const std::string& dir, bool movie, int max_frames,
                                        const std::string& units) {
  return api().render_run_dir(dir, movie, max_frames, units);
}
std::vector<std::string> render_boundary_dir(const std::string& dir, const std::string& over) {
  return api().render_boundary_dir(dir, over);
}
std::vector<std::string> render_phase_extras(const std::string& dir) {
  return api().render_phase_extras(dir);
}
std::string convergence_png(const ConvergencePlot& c) { return api().convergence_png(c); }

}  // namespace podia::render
