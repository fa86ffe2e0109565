#pragma once
/// The columns of results.csv (one row a run) and cells.csv (one row a cell), each with its
/// type, unit and meaning: what `podia measures` prints and `podia.measures()` returns. The
/// run measures come from analysis/run_measures.hpp's list (PODIA_RUN_MEASURES), so a measure
/// added there appears here; its unit is named in measures.cpp (a test checks every one is).
#include <string>
#include <vector>

namespace podia::driver {

struct MeasureInfo {
  std::string table;   ///< results or cells
  std::string column;  ///< the column's name; "<axes>" stands for the sweep's axes
  std::string type;    ///< number, whole number or word
  std::string unit;    ///< model units: L (length), T (time), F (force), rad; "-" for none
  std::string meaning;
};

/// Every column of results.csv, then of cells.csv, in the files' order.
const std::vector<MeasureInfo>& measure_table();

/// The table as `podia measures` prints it (aligned columns), or as Markdown (`--markdown`).
std::string format_measures_text();
std::string format_measures_markdown();

}  // namespace podia::driver
