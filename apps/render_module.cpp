// libpodia_render.so's one exported symbol: render/'s entry points, for a command built with
// the same layouts (backend/module.hpp's abi_tag).
#include "apps/render_api.hpp"
#include "backend/module.hpp"
#include "render/boundary.hpp"
#include "render/phase_extras.hpp"
#include "render/render.hpp"

extern "C" __attribute__((visibility("default"))) const void* podia_render_entry(const char* abi) {
  namespace r = podia::render;
  static const r::ModuleApi api{
      [](const std::string& d) { return r::render_sweep_dir(d); },
      [](const std::string& d, bool movie, int frames, const std::string& units) {
        return r::render_run_dir(d, movie, frames, units);
      },
      [](const std::string& d, const std::string& over) { return r::render_boundary_dir(d, over); },
      [](const std::string& d) { return r::render_phase_extras(d); },
      [](const r::ConvergencePlot& c) { return r::convergence_png(c); }};
  if (!abi || podia::module::abi_tag() != abi) return nullptr;
  return &api;
}
