#include "api/measures.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "analysis/run_measures.hpp"

namespace podia::driver {
namespace {

/// The unit of each run measure (model units: docs/model.md; L = l_max - l_min, F = k_p L).
const std::map<std::string_view, std::string_view>& run_units() {
  static const std::map<std::string_view, std::string_view> u = {{"failure", "-"},
                                                                 {"failure_time", "T"},
                                                                 {"gait", "-"},
                                                                 {"x_displacement", "L"},
                                                                 {"mean_speed", "L/T"},
                                                                 {"mean_height", "L"},
                                                                 {"max_abs_beta", "rad"},
                                                                 {"min_clearance", "L"},
                                                                 {"mean_p", "-"},
                                                                 {"frequency", "1/T"},
                                                                 {"peak_share", "-"},
                                                                 {"y_std", "L"},
                                                                 {"band_amplitude", "L"},
                                                                 {"cost_of_locomotion", "F/T"},
                                                                 {"cost_of_transport", "F"},
                                                                 {"mean_stroke", "T"},
                                                                 {"steps", "-"},
                                                                 {"strokes", "-"},
                                                                 {"push_work", "F L"},
                                                                 {"pull_work", "F L"},
                                                                 {"pull_fraction", "-"},
                                                                 {"adhesion_detachments", "-"},
                                                                 {"friction_detachments", "-"},
                                                                 {"x_total", "L"},
                                                                 {"capped_steps", "-"}};
  return u;
}

template <class T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, double>) return "number";
  if constexpr (std::is_same_v<T, int>) return "whole number";
  return "word";
}

std::vector<MeasureInfo> make_table() {
  const char* axes = "the sweep's axes, one column each (its key's unit: podia keys)";
  std::vector<MeasureInfo> t = {
      {"results", "run", "whole number", "-", "the run's number, 0 .. runs - 1"},
      {"results", "cell", "whole number", "-", "its cell (cells.csv's row)"},
      {"results", "<axes>", "number", "key", axes},
      {"results", "state", "whole number", "-", "its initial state (or perturbation draw) within the cell"},
      {"results", "status", "word", "-", "ok, or failed (failure names the clause)"}};
#define PODIA_X(type, name, init, meaning)                                               \
  {                                                                                      \
    auto u = run_units().find(#name);                                                    \
    if (u == run_units().end()) throw std::logic_error("no unit for measure " #name);    \
    t.push_back({"results", #name, type_name<type>(), std::string(u->second), meaning}); \
  }
  using analysis::Failure;
  using analysis::Gait;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  const std::vector<MeasureInfo> cells = {
      {"cells", "cell", "whole number", "-", "the cell's number (results.csv's cell)"},
      {"cells", "<axes>", "number", "key", axes},
      {"cells", "runs", "whole number", "-", "runs in the cell"},
      {"cells", "fail_fraction", "number", "-", "share of its runs that failed (any failure clause)"},
      {"cells", "crawl_fraction", "number", "-", "share of its runs that crawl"},
      {"cells", "bounce_fraction", "number", "-", "share of its runs that bounce"},
      {"cells", "p_mean", "number", "-", "mean of mean_p over the stable runs"},
      {"cells", "p_std", "number", "-", "standard deviation of mean_p over the stable runs"},
      {"cells", "speed_mean", "number", "L/T", "mean of mean_speed over the stable runs"},
      {"cells", "speed_std", "number", "L/T", "standard deviation of mean_speed over the stable runs"},
      {"cells", "cost_mean", "number", "F/T", "mean of cost_of_locomotion over the stable runs"},
      {"cells", "cot_mean", "number", "F", "mean of cost_of_transport over the stable runs"}};
  t.insert(t.end(), cells.begin(), cells.end());
  return t;
}

}  // namespace

const std::vector<MeasureInfo>& measure_table() {
  static const std::vector<MeasureInfo> t = make_table();
  return t;
}

std::string format_measures_text() {
  std::size_t w_col = 6, w_type = 4, w_unit = 4;
  for (const auto& m : measure_table()) {
    w_col = std::max(w_col, m.column.size());
    w_type = std::max(w_type, m.type.size());
    w_unit = std::max(w_unit, m.unit.size());
  }
  auto pad = [](const std::string& s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  std::string out = pad("table", 7) + "  " + pad("column", w_col) + "  " + pad("type", w_type) + "  " +
                    pad("unit", w_unit) + "  meaning\n";
  for (const auto& m : measure_table())
    out += pad(m.table, 7) + "  " + pad(m.column, w_col) + "  " + pad(m.type, w_type) + "  " +
           pad(m.unit, w_unit) + "  " + m.meaning + "\n";
  out +=
      "\nModel units: L = l_max - l_min (length), T (time), F = k_p L (force), rad; key: the axis key's "
      "unit.\n"
      "A window's measure is NaN (nan in the files) when the run failed before the window ended.\n";
  return out;
}

std::string format_measures_markdown() {
  std::string out = "| table | column | type | unit | meaning |\n|---|---|---|---|---|\n";
  for (const auto& m : measure_table()) {
    std::string meaning = m.meaning;
    for (std::size_t i = 0; (i = meaning.find('|', i)) != std::string::npos; i += 2)
      meaning.replace(i, 1, "\\|");
    out += "| " + m.table + " | `" + m.column + "` | " + m.type + " | " + m.unit + " | " + meaning + " |\n";
  }
  return out;
}

}  // namespace podia::driver
