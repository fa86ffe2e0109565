#pragma once
/// podia's optional parts that link large libraries are modules opened at run time (dlopen),
/// so the command, libpodia and the Python module start without them and run where they are
/// not installed:
///   libpodia_cuda.so    the CUDA backend (links libcudart; `--backend cuda`)
///   libpodia_render.so  images and movies (links OpenCV's imgproc, imgcodecs, videoio)
/// A module is looked for in $PODIA_MODULE_DIR when set, else beside the binary that holds this
/// code and in <libdir>/podia/ relative to it (the build tree and an installed tree alike:
/// bin/../lib/podia, lib/podia, lib/python3/dist-packages/podia/../../../podia).
#include <string>

#include "analysis/run_measures.hpp"
#include "ensemble/engine.hpp"

namespace podia::module {

/// The ABI tag every module checks before it hands out its functions: a module from another
/// build (other struct layouts) answers nullptr and is refused.
inline std::string abi_tag() {
  return "podia-module-1 " + std::to_string(sizeof(EngineConfig)) + " " + std::to_string(sizeof(RunInput)) +
         " " + std::to_string(sizeof(analysis::RunMeasures)) + " " + std::to_string(sizeof(EngineOptions)) +
         " gxx" + std::to_string(__GXX_ABI_VERSION);
}

/// The entry `symbol` of module `file` (e.g. "libpodia_cuda.so", "podia_cuda_entry"), called
/// with abi_tag(); nullptr with `why` set (one line to follow the module's name: "is not
/// installed", "does not open: <dlerror>" (a missing library of its own, e.g. libcudart), or
/// "... is from another build"). Opened once.
const void* open(const std::string& file, const std::string& symbol, std::string* why);

}  // namespace podia::module
