#pragma once
/// Output files that appear whole or not at all: each is written to a hidden temporary
/// name in the output folder (io::AtomicFile) and renamed into place by `commit`, once
/// everything is ready. Every write is checked; the first failure throws io::IoError.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/io.hpp"

namespace podia {

class OutputSet {
 public:
  explicit OutputSet(std::filesystem::path dir) : dir_(std::move(dir)) {}
  /// A file `name` inside the folder (the folder is created on first use).
  io::AtomicFile& open(const std::string& name);
  /// Writes, syncs and renames each file into place, in the order opened. Uncommitted
  /// (an exception before this), the destructor removes every temporary.
  void commit();

 private:
  std::filesystem::path dir_;
  std::vector<std::unique_ptr<io::AtomicFile>> files_;
};

/// `%.17g`: enough digits that a double reads back bit for bit.
std::string exact(double v);

}  // namespace podia
