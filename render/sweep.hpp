#pragma once
/// A sweep folder as `podia sweep` writes it: sweep.json (kind, axes, fixed model),
/// cells.csv (one row per cell) and results.csv (one row per run).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "render/table.hpp"

namespace podia::render {

struct SweepAxis {
  std::string name;
  std::vector<double> values;  // in sweep order
};

struct Sweep {
  std::string dir;
  std::string kind;  // "grid" or "montecarlo"
  std::vector<SweepAxis> axes;
  nlohmann::json model;          // fixed parameter values (may be empty)
  nlohmann::json measure;        // the measure windows (metric_from, metric_to, ...; may be empty)
  std::optional<Table> cells;    // cells.csv, when present
  std::optional<Table> results;  // results.csv, when present
};

/// Reads DIR/sweep.json and whichever CSVs exist; throws on a malformed file.
Sweep read_sweep(const std::string& dir);

/// One cell quantity on the (first axis) x (second axis) grid: value[iy * nx + ix], NaN where absent.
struct GridField {
  int nx = 0, ny = 0;
  std::vector<double> value;
  double at(int ix, int iy) const { return value[std::size_t(iy) * std::size_t(nx) + std::size_t(ix)]; }
};
/// Places cells.csv column `column` on the grid of the sweep's first two axes
/// (each row's axis values matched to the nearest listed axis value).
GridField grid_field(const Sweep& s, const std::string& column);

/// "gamma = 50, feet = 10, ..." for the fixed parameters that are not swept.
std::string fixed_parameters(const Sweep& s);

}  // namespace podia::render
