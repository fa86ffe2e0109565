#include "render/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "render/plot.hpp"

namespace podia::render {

namespace fs = std::filesystem;

Sweep read_sweep(const std::string& dir) {
  Sweep s;
  s.dir = dir;
  const std::string jpath = (fs::path(dir) / "sweep.json").string();
  const nlohmann::json j = read_json(jpath);
  s.kind = j.value("kind", std::string("grid"));
  if (j.contains("model") && j["model"].is_object()) s.model = j["model"];
  if (j.contains("measure") && j["measure"].is_object()) s.measure = j["measure"];
  if (!j.contains("axes") || !j["axes"].is_array()) throw std::runtime_error(jpath + ": no 'axes' list");
  for (const auto& a : j["axes"]) {
    SweepAxis ax;
    if (!a.contains("name") || !a["name"].is_string())
      throw std::runtime_error(jpath + ": an axis has no 'name'");
    ax.name = a["name"].get<std::string>();
    if (a.contains("values") && a["values"].is_array())
      for (const auto& v : a["values"])
        ax.values.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
    s.axes.push_back(std::move(ax));
  }
  const fs::path cells = fs::path(dir) / "cells.csv", results = fs::path(dir) / "results.csv";
  if (fs::exists(cells)) s.cells = Table::read(cells.string());
  if (fs::exists(results)) s.results = Table::read(results.string());
  // An axis listed without values takes the sorted distinct values of its column.
  for (auto& ax : s.axes) {
    if (!ax.values.empty()) continue;
    const Table* t = s.cells ? &*s.cells : s.results ? &*s.results : nullptr;
    if (!t) continue;
    auto v = t->numbers(ax.name);
    std::erase_if(v, [](double x) { return !std::isfinite(x); });
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    ax.values = v;
  }
  return s;
}

namespace {
int nearest(const std::vector<double>& values, double v) {
  int best = -1;
  double d = INFINITY;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::abs(values[i] - v) < d) d = std::abs(values[i] - v), best = int(i);
  return best;
}
}  // namespace

GridField grid_field(const Sweep& s, const std::string& column) {
  if (s.axes.size() < 2) throw std::runtime_error(s.dir + ": a grid map needs two axes");
  if (!s.cells) throw std::runtime_error(s.dir + "/cells.csv: missing");
  const Table& t = *s.cells;
  GridField g;
  g.nx = int(s.axes[0].values.size());
  g.ny = int(s.axes[1].values.size());
  if (g.nx == 0 || g.ny == 0) throw std::runtime_error(s.dir + "/sweep.json: an axis has no values");
  g.value.assign(std::size_t(g.nx) * std::size_t(g.ny), std::numeric_limits<double>::quiet_NaN());
  const auto xs = t.numbers(s.axes[0].name), ys = t.numbers(s.axes[1].name), v = t.numbers(column);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const int ix = nearest(s.axes[0].values, xs[i]), iy = nearest(s.axes[1].values, ys[i]);
    if (ix >= 0 && iy >= 0) g.value[std::size_t(iy) * std::size_t(g.nx) + std::size_t(ix)] = v[i];
  }
  return g;
}

std::string fixed_parameters(const Sweep& s) {
  if (!s.model.is_object()) return {};
  std::vector<std::string> swept;
  for (const auto& a : s.axes) swept.push_back(a.name);
  // The parameters that shape a phase diagram first, then the setting.
  static const char* keys[] = {"feet", "mg", "gamma", "fmax", "spacing", "dtheta", "terrain", "t_end"};
  std::string out;
  for (const char* k : keys) {
    if (!s.model.contains(k) || std::find(swept.begin(), swept.end(), k) != swept.end()) continue;
    if (std::string(k) == "fmax" && (std::find(swept.begin(), swept.end(), "fmax_std") != swept.end()))
      continue;
    const auto& v = s.model[k];
    std::string text;
    if (v.is_number()) {
      text = is_angle_axis(k) ? pi_label(v.get<double>()) : fmt_num(v.get<double>());
    } else if (v.is_string()) {
      text = v.get<std::string>();
    } else if (v.is_array() && !v.empty() && v[0].is_number()) {
      const double first = v[0].get<double>();
      bool same = true;
      for (const auto& e : v) same = same && e.is_number() && e.get<double>() == first;
      text = same ? fmt_num(first) : "per-foot";
    } else {
      continue;
    }
    std::string sym = std::string(k) == "t_end" ? std::string("$t_{end}$") : axis_symbol(k);
    if (const auto cut = sym.find(" ("); cut != std::string::npos) sym.resize(cut);  // "$N$ (feet)" -> "$N$"
    out += (out.empty() ? "" : ", ") + sym + " = " + text;
  }
  return out;
}

}  // namespace podia::render
