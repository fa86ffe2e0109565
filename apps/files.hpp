#pragma once
/// Output files that appear whole or not at all: each is written to a hidden temporary
/// name in the output folder and renamed into place by `commit`, once everything is ready.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace podia {

class OutputSet {
 public:
  explicit OutputSet(std::filesystem::path dir) : dir_(std::move(dir)) {}
  ~OutputSet();
  /// A stream for `name` inside the folder (created on first use).
  std::ofstream& open(const std::string& name);
  /// Closes every stream and renames each temporary into place.
  void commit();

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::string, std::ofstream>> files_;
  bool committed_ = false;
};

/// `%.17g`: enough digits that a double reads back bit for bit.
std::string exact(double v);

}  // namespace podia
