#include "render/table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io/io.hpp"

namespace podia::render {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (auto& c : out) {  // trim blanks so " 1.5" and "1.5 " read alike
    const auto b = c.find_first_not_of(" \t");
    const auto e = c.find_last_not_of(" \t");
    c = b == std::string::npos ? std::string() : c.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

double parse_number(const std::string& cell) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (cell.empty()) return nan;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size()) return nan;  // text such as "ok" or "crawl"
  return v;
}

Table Table::read(const std::string& path) {
  return parse(io::read_input(path, "the table", io::kTableBytes), path);
}

nlohmann::json read_json(const std::string& path) {
  const std::string text = io::read_input(path, "the metadata", io::kConfigBytes);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error(path + ": not valid JSON");
  }
}

Table Table::parse(const std::string& text, const std::string& source) {
  Table t;
  t.source_ = source;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;  // a trailing blank line is harmless
    auto cells = split(line);
    if (!header) {
      t.names_ = std::move(cells);
      t.cells_.assign(t.names_.size(), {});
      header = true;
      continue;
    }
    if (cells.size() != t.names_.size())
      throw std::runtime_error(source + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
                               " cells, header has " + std::to_string(t.names_.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) t.cells_[k].push_back(std::move(cells[k]));
    ++t.rows_;
  }
  if (!header) throw std::runtime_error(source + ": empty (no header line)");
  return t;
}

int Table::index(const std::string& name) const {
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (names_[k] == name) return int(k);
  return -1;
}

int Table::require(const std::string& name) const {
  const int k = index(name);
  if (k < 0) throw std::runtime_error(source_ + ": no column '" + name + "'");
  return k;
}

std::vector<double> Table::numbers(const std::string& name) const {
  const auto& col = cells_[std::size_t(require(name))];
  std::vector<double> out(col.size());
  for (std::size_t i = 0; i < col.size(); ++i) out[i] = parse_number(col[i]);
  return out;
}

const std::vector<std::string>& Table::text(const std::string& name) const {
  return cells_[std::size_t(require(name))];
}

std::vector<std::vector<double>> Table::numbered(const std::string& prefix) const {
  std::vector<std::vector<double>> out;
  for (int n = 0; has(prefix + std::to_string(n)); ++n) out.push_back(numbers(prefix + std::to_string(n)));
  return out;
}

}  // namespace podia::render
