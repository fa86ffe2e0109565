#include "apps/files.hpp"

#include <cstdio>
#include <stdexcept>

namespace podia {

OutputSet::~OutputSet() {
  if (committed_) return;
  for (auto& [name, s] : files_) {
    s.close();
    std::error_code ec;
    std::filesystem::remove(dir_ / ("." + name + ".tmp"), ec);
  }
}

std::ofstream& OutputSet::open(const std::string& name) {
  std::filesystem::create_directories(dir_);
  auto& [n, s] = files_.emplace_back(name, std::ofstream(dir_ / ("." + name + ".tmp")));
  if (!s) throw std::runtime_error("cannot write " + (dir_ / name).string());
  return s;
}

void OutputSet::commit() {
  for (auto& [name, s] : files_) {
    s.close();
    if (!s) throw std::runtime_error("failed writing " + (dir_ / name).string());
  }
  for (auto& [name, s] : files_) std::filesystem::rename(dir_ / ("." + name + ".tmp"), dir_ / name);
  committed_ = true;
}

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace podia
