#pragma once
/// Numbers and table cells in the text of a report (REPORT.md and its sections): one formatter.
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace podia::report {

/// `v` to `digits` significant digits (%g); "inf" / "-inf"; `nan` for NaN.
inline std::string num(double v, int digits = 3, std::string_view nan = "n/a") {
  if (std::isnan(v)) return std::string(nan);
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

/// `v` to the last bit (%.17g), as a TOML value that reads back exactly.
inline std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// Text for a Markdown table cell: its pipes escaped.
inline std::string cell(std::string_view s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += '\\';
    o += c;
  }
  return o;
}

}  // namespace podia::report
