#include "apps/files.hpp"

#include <cstdio>

namespace podia {

io::AtomicFile& OutputSet::open(const std::string& name) {
  io::create_folders(dir_);
  files_.push_back(std::make_unique<io::AtomicFile>(dir_ / name));
  return *files_.back();
}

void OutputSet::commit() {
  for (auto& f : files_) f->commit();
}

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace podia
