#pragma once
/// A CSV table as podia writes them: one header line, comma-separated cells, no quoting.
/// Every cell is kept as text; numeric views parse it (`nan`, `inf` and empty cells read as
/// NaN, as does any text such as a status or gait name).
///
/// (OpenCV's cv::ml::TrainData::loadFromCSV would need the ml module, which podia does not
/// link, and it drops the text columns we need; this reader is small enough to own.)
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace podia::render {

class Table {
 public:
  /// Reads `path`. Throws std::runtime_error naming the file (and line) when it cannot be
  /// opened, has no header, or a row's cell count differs from the header's.
  static Table read(const std::string& path);
  /// Parses CSV text; `source` names it in error messages.
  static Table parse(const std::string& text, const std::string& source);

  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return rows_; }
  bool has(const std::string& name) const { return index(name) >= 0; }
  /// Column position, or -1 when absent.
  int index(const std::string& name) const;
  /// A column as numbers; throws "FILE: no column 'name'" when absent.
  std::vector<double> numbers(const std::string& name) const;
  /// A column as text; throws when absent.
  const std::vector<std::string>& text(const std::string& name) const;
  /// Columns whose names start with `prefix` followed by 0, 1, ... in order (theta_0, theta_1, ...).
  std::vector<std::vector<double>> numbered(const std::string& prefix) const;
  const std::string& source() const { return source_; }

 private:
  int require(const std::string& name) const;
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> cells_;  // cells_[column][row]
  std::size_t rows_ = 0;
};

/// One cell as a number: NaN for empty, `nan` or non-numeric text.
double parse_number(const std::string& cell);

/// A JSON file podia wrote (sweep.json, run.json, boundary.json), read through io::read_input
/// (a read error or a special file is an io::IoError); one that is not JSON is a
/// std::runtime_error naming it.
nlohmann::json read_json(const std::string& path);

}  // namespace podia::render
