#include "backend/module.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#ifndef PODIA_MODULE_LIBDIR
#define PODIA_MODULE_LIBDIR "lib"
#endif
#ifndef PODIA_MODULE_FROM_PYTHON
#define PODIA_MODULE_FROM_PYTHON "../../../podia"
#endif

namespace podia::module {
namespace fs = std::filesystem;

namespace {

/// The folder of the binary (command, libpodia.so, the Python module) that holds this function.
fs::path own_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_folder), &info) && info.dli_fname && *info.dli_fname) {
    std::error_code ec;
    fs::path p = fs::canonical(fs::path(info.dli_fname), ec);
    if (!ec) return p.parent_path();
  }
  std::error_code ec;
  return fs::canonical("/proc/self/exe", ec).parent_path();
}

std::vector<fs::path> candidates(const std::string& file) {
  if (const char* d = std::getenv("PODIA_MODULE_DIR"); d && *d) return {fs::path(d) / file};
  const fs::path here = own_folder();
  const fs::path lib = PODIA_MODULE_LIBDIR;
  return {here / file,                                // a pip-installed package, beside _podia
          here / "podia" / file,                      // libpodia.so in <libdir>
          here / ".." / lib / "podia" / file,         // the command in <bindir>, build/apps, build/tests
          here / ".." / ".." / lib / "podia" / file,  // build/python/podia
          here / PODIA_MODULE_FROM_PYTHON / file};    // <prefix>/lib/python3/dist-packages/podia
}

struct Opened {
  const void* entry = nullptr;
  std::string why;
};

}  // namespace

const void* open(const std::string& file, const std::string& symbol, std::string* why) {
  static std::mutex m;
  static std::map<std::string, Opened> cache;
  const std::lock_guard lock(m);
  auto it = cache.find(file);
  if (it == cache.end()) {
    Opened o;
    o.why = "is not installed";
    for (const auto& p : candidates(file)) {
      std::error_code ec;
      if (!fs::exists(p, ec)) continue;
      void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        const char* e = dlerror();
        o.why = "does not open: " + std::string(e ? e : "unknown error");
        break;
      }
      using Entry = const void* (*)(const char*);
      auto f = reinterpret_cast<Entry>(dlsym(h, symbol.c_str()));
      const void* api = f ? f(abi_tag().c_str()) : nullptr;
      if (!api) {
        o.why = "at " + p.lexically_normal().string() +
                " is from another build of podia (install the one of this build)";
        dlclose(h);
        break;
      }
      o.entry = api;
      o.why.clear();
      break;
    }
    it = cache.emplace(file, std::move(o)).first;
  }
  if (why) *why = it->second.why;
  return it->second.entry;
}

}  // namespace podia::module
