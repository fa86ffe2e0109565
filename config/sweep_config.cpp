#include "config/sweep_config.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "config/sweep_keys.hpp"
#include "io/io.hpp"
#include "presets/presets.hpp"

namespace podia {
namespace {

std::string num(double v) { return keys::number_text(v); }

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw ConfigError("key '" + key + "': " + what);
}

double number(const toml::node& n, const std::string& key) {
  if (!(n.is_integer() || n.is_floating_point())) fail(key, "must be a number");
  return *n.value<double>();
}

/// A whole number in [lo, hi] (a TOML integer, checked before any narrowing).
std::int64_t whole(const toml::node& n, const std::string& key, std::int64_t lo, std::int64_t hi) {
  if (!n.is_integer()) fail(key, "must be a whole number");
  const std::int64_t v = *n.value<std::int64_t>();
  if (v < lo || v > hi)
    fail(key, "must be >= " + std::to_string(lo) + " and <= " + std::to_string(hi) + " (got " +
                  std::to_string(v) + ")");
  return v;
}

/// `{from, to, steps}` or a list of numbers (or one number): finite and strictly increasing.
std::vector<double> axis_values(const toml::node& n, const std::string& key) {
  std::vector<double> v;
  if (const toml::table* t = n.as_table()) {
    for (auto&& [k, x] : *t)
      if (k.str() != "from" && k.str() != "to" && k.str() != "steps")
        fail(key + "." + std::string(k.str()), "unknown key");
    if (!t->contains("from") || !t->contains("to") || !t->contains("steps"))
      fail(key, "needs from, to and steps");
    const double from = number(*t->get("from"), key + ".from"), to = number(*t->get("to"), key + ".to");
    if (!std::isfinite(from)) fail(key + ".from", "must be a finite number (got " + num(from) + ")");
    if (!std::isfinite(to)) fail(key + ".to", "must be a finite number (got " + num(to) + ")");
    const std::int64_t steps = whole(*t->get("steps"), key + ".steps", 1, 1000000);
    if (steps > 1 && !(from < to)) fail(key, "from must be < to (got " + num(from) + " and " + num(to) + ")");
    for (std::int64_t i = 0; i < steps; ++i)
      v.push_back(steps == 1 ? from : from + (to - from) * double(i) / double(steps - 1));
  } else if (const toml::array* a = n.as_array()) {
    for (const toml::node& e : *a) v.push_back(number(e, key));
    if (v.empty()) fail(key, "is an empty axis");
    if (v.size() > 1000000) fail(key, "has more than 1000000 values");
  } else {
    v.push_back(number(n, key));
  }
  for (double x : v)
    if (!std::isfinite(x)) fail(key, "values must be finite (got " + num(x) + ")");
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1]))
      fail(key, "values must be strictly increasing (got " + num(v[i]) + " after " + num(v[i - 1]) + ")");
  return v;
}

/// One CSV cell as a finite number: the whole cell (spaces around it allowed), nothing else.
bool parse_cell(std::string_view c, double& out) {
  while (!c.empty() && (c.front() == ' ' || c.front() == '\t')) c.remove_prefix(1);
  while (!c.empty() && (c.back() == ' ' || c.back() == '\t' || c.back() == '\r')) c.remove_suffix(1);
  if (c.empty()) return false;
  if (c.front() == '+') c.remove_prefix(1);
  const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), out);
  return ec == std::errc() && end == c.data() + c.size() && std::isfinite(out);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

/// The identity of a resolved sweep: the per-thread cell cache in SweepConfig::cell checks it.
std::atomic<std::uint64_t> next_sweep_id{1};

}  // namespace

std::vector<std::vector<double>> read_initial_states(const std::string& path, int feet,
                                                     std::vector<double>& y0, std::string* fnv1a64) {
  const std::string key = "sweep.initial_states_file";
  const std::string bytes = io::read_input(path, key, io::kDataBytes);
  if (fnv1a64) *fnv1a64 = io::fnv1a64_hex(bytes);
  std::istringstream in(bytes);
  std::string line;
  if (!std::getline(in, line)) fail(key, "'" + path + "' is empty");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
  std::vector<std::string> head = split_csv(line);
  for (auto& c : head) {
    while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
    while (!c.empty() && c.front() == ' ') c.erase(0, 1);
  }
  int y0_col = -1;
  std::vector<int> theta_col(std::size_t(feet), -1);
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == "y0") {
      if (y0_col >= 0) fail(key, path + ":1: column 'y0' appears twice");
      y0_col = int(i);
      continue;
    }
    int n = -1;
    bool ok = head[i].rfind("theta_", 0) == 0 && head[i].size() > 6;
    if (ok) {
      const char* b = head[i].data() + 6;
      const auto [end, ec] = std::from_chars(b, head[i].data() + head[i].size(), n);
      ok = ec == std::errc() && end == head[i].data() + head[i].size();
    }
    if (!ok || n < 0 || n >= feet)
      fail(key, path + ":1: unexpected column '" + head[i] + "' (want theta_0..theta_" +
                    std::to_string(feet - 1) + " and optional y0)");
    if (theta_col[std::size_t(n)] >= 0) fail(key, path + ":1: column '" + head[i] + "' appears twice");
    theta_col[std::size_t(n)] = int(i);
  }
  for (int n = 0; n < feet; ++n)
    if (theta_col[std::size_t(n)] < 0) fail(key, path + ": missing column theta_" + std::to_string(n));
  std::vector<std::vector<double>> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells_text = split_csv(line);
    const std::string at = path + ":" + std::to_string(lineno) + ": ";
    if (cells_text.size() != head.size())
      fail(key, at + std::to_string(cells_text.size()) + " columns, the header has " +
                    std::to_string(head.size()));
    std::vector<double> cells(cells_text.size());
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (!parse_cell(cells_text[i], cells[i]))
        fail(key, at + "'" + cells_text[i] + "' is not a finite number");
    std::vector<double> th(static_cast<std::size_t>(feet));
    for (int n = 0; n < feet; ++n) {
      th[std::size_t(n)] = cells[std::size_t(theta_col[std::size_t(n)])];
      if (std::abs(th[std::size_t(n)]) >= std::numbers::pi / 2)
        fail(key, at + "angles must lie in (-pi/2, pi/2)");
    }
    rows.push_back(th);
    if (y0_col >= 0) {
      const double y = cells[std::size_t(y0_col)];
      if (!(y > 0)) fail(key, at + "y0 must be > 0 (got " + num(y) + ")");
      y0.push_back(y);
    }
  }
  if (rows.empty()) fail(key, "'" + path + "' has no initial states");
  return rows;
}

namespace {

/// A run's model keys may also be written as they are named everywhere else (`podia keys`,
/// a sweep file): `model.mg` or a `[model]` table. They are moved to the top level, where a
/// run keeps them, as each source is applied, so a later source still overrides an earlier one.
void hoist_model(toml::table& t) {
  const toml::node* m = t.get("model");
  if (!m) return;
  const toml::table* sub = m->as_table();
  if (!sub) throw ConfigError("key 'model': must be a table of model keys (model.mg = 1.5, or [model])");
  const toml::table moved = *sub;
  t.erase("model");
  for (auto&& [k, v] : moved) t.insert_or_assign(k, v);
}

}  // namespace

toml::table run_table(const std::string& preset, const std::string& file,
                      const std::vector<std::string>& sets) {
  toml::table t;
  if (!preset.empty())
    t = preset_table(preset, presets::run_preset(preset), presets::run_preset_names(), "run");
  if (!file.empty()) {
    toml::table f = parse_toml_file(file);
    hoist_model(f);
    merge_into(t, f);
  }
  for (const auto& s : sets) {
    apply_set(t, s);
    hoist_model(t);
  }
  return t;
}

namespace {

/// The sweep preset `preset` (none if empty), with `config` (may be null) merged over it.
toml::table preset_and_config(const std::string& preset, const toml::table* config) {
  toml::table t;
  if (!preset.empty())
    t = preset_table(preset, presets::sweep_preset(preset), presets::sweep_preset_names(), "sweep");
  if (config) merge_into(t, *config);
  return t;
}

}  // namespace

toml::table sweep_table(const std::string& preset, const std::string& file,
                        const std::vector<std::string>& sets) {
  if (file.empty()) return finish_sweep_table(preset_and_config(preset, nullptr), sets);
  const toml::table config = parse_toml_file(file);
  return finish_sweep_table(preset_and_config(preset, &config), sets);
}

toml::table sweep_table_text(const std::string& preset, std::string_view text, std::string_view origin,
                             const std::vector<std::string>& sets) {
  const toml::table config = parse_toml(text, origin);
  return finish_sweep_table(preset_and_config(preset, &config), sets);
}

toml::table finish_sweep_table(toml::table t, const std::vector<std::string>& sets) {
  // Remember the order the axes were written in (toml++ keeps keys sorted) before --set
  // replaces nodes and their source positions.
  if (toml::table* sw = t.get_as<toml::table>("sweep"); sw && !sw->contains("order")) {
    std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, std::string>> pos;
    for (auto&& [k, v] : *sw) {
      const std::string key(k.str());
      if (keys::find("sweep", key)) continue;
      pos.push_back({{v.source().begin.line, v.source().begin.column}, key});
    }
    std::stable_sort(pos.begin(), pos.end());
    toml::array order;
    for (auto&& [p, key] : pos) order.push_back(key);
    if (!order.empty()) sw->insert_or_assign("order", std::move(order));
  }
  for (const auto& s : sets) {
    // A bare model key (`--set dt=0.005`) means the [model] table.
    const auto eq = s.find('=');
    const std::string key = s.substr(0, eq == std::string::npos ? 0 : eq);
    const bool bare = key.find('.') == std::string::npos;
    apply_set(t, bare ? "model." + s : s);
  }
  return t;
}

namespace {

/// The run tables: [model] (optionally starting from a run preset), [measure] and [rule],
/// resolved into the sweep's base run, windows and rule.
void read_run_tables(const toml::table& doc, SweepConfig& s) {
  if (const toml::table* m = doc.get_as<toml::table>("model")) {
    if (const toml::node* p = m->get("preset")) {
      if (!p->is_string()) fail("model.preset", "must be a string");
      const auto text = presets::run_preset(*p->value<std::string>());
      if (!text) fail("model.preset", "unknown run preset '" + *p->value<std::string>() + "'");
      s.model_table = parse_toml(*text, "preset");
    }
    toml::table rest = *m;
    rest.erase("preset");
    merge_into(s.model_table, rest);
  }
  if (const toml::table* m = doc.get_as<toml::table>("measure")) s.measure_table = *m;
  if (const toml::table* r = doc.get_as<toml::table>("rule")) s.rule_table = *r;
  s.base = resolve_run(s.model_table, "model.");
  s.model_json = podia::to_json(s.base);
  s.windows = resolve_windows(&s.measure_table, s.base.t_end, s.base.sample_dt, s.base.model.feet);
  s.rule = resolve_rule(&s.rule_table);
}

/// [sweep]'s entries in axis order: `order` (which sweep_table fills with the order they were
/// written in; toml++ iterates keys alphabetically), then any other alphabetically.
std::vector<std::pair<std::string, const toml::node*>> sweep_items(const toml::table& sw) {
  std::vector<std::string> order;
  if (const toml::node* o = sw.get("order")) {
    const toml::array* a = o->as_array();
    if (!a) fail("sweep.order", "must be a list of axis names");
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail("sweep.order", "must be a list of axis names");
      const std::string name = *e.value<std::string>();
      if (!sw.contains(name)) fail("sweep.order", "names '" + name + "', which is not an axis");
      order.push_back(name);
    }
  }
  std::vector<std::pair<std::string, const toml::node*>> items;
  for (const std::string& name : order) items.emplace_back(name, sw.get(name));
  for (auto&& [k, v] : sw)
    if (k.str() != "order" && std::find(order.begin(), order.end(), std::string(k.str())) == order.end())
      items.emplace_back(std::string(k.str()), &v);
  return items;
}

/// One axis of [sweep]: "KEY" (a model key), "measure.KEY" or "rule.KEY"; every value must make
/// a valid cell, checked alone as its table would be.
Axis read_axis(const SweepConfig& s, const std::string& key, const toml::node& v) {
  std::string table = "model", name = key;
  if (const auto dot = key.find('.'); dot != std::string::npos) {
    table = key.substr(0, dot);
    name = key.substr(dot + 1);
    if (table == "model") fail("sweep." + key, "write a model key as '" + name + "'");
    if (table != "measure" && table != "rule")
      fail("sweep." + key, "unknown axis (a [measure] or [rule] key is 'measure.KEY' or 'rule.KEY')");
  }
  const keys::Key* row = keys::find(table, name);
  if (!row)
    fail("sweep." + key, "unknown axis" + keys::did_you_mean(name, keys::names_of(table)) +
                             " (`podia keys` lists the keys that may be swept)");
  if (row->sweep == keys::Sweep::fixed)
    fail("sweep." + key, "cannot be swept (a " + std::string(row->type) + " shared by every run of a sweep)");
  Axis a{key, axis_values(v, "sweep." + key), row->sweep};
  for (double x : a.values) {
    try {
      if (table == "model") {
        toml::table probe = s.model_table;
        probe.insert_or_assign(name, x);
        const RunConfig rc = resolve_run(probe, "model.", &s.base);
        resolve_windows(&s.measure_table, rc.t_end, rc.sample_dt, rc.model.feet);
      } else if (table == "measure") {
        toml::table probe = s.measure_table;
        probe.insert_or_assign(name, x);
        resolve_windows(&probe, s.base.t_end, s.base.sample_dt, s.base.model.feet);
      } else {
        toml::table probe = s.rule_table;
        probe.insert_or_assign(name, x);
        resolve_rule(&probe);
      }
    } catch (const ConfigError& e) {
      fail("sweep." + key, "value " + num(x) + " is invalid: " + e.what());
    }
  }
  return a;
}

/// [sweep]: the initial states (a count or a file) and the axes. Returns whether a count of
/// initial states was given.
bool read_sweep_table(const toml::table& sw, SweepConfig& s, const std::string& base_dir) {
  bool states_given = false;
  for (auto&& [key, vp] : sweep_items(sw)) {
    const toml::node& v = *vp;
    if (key == "initial_states") {
      s.states = int(whole(v, "sweep.initial_states", 1, 1000000));
      states_given = true;
    } else if (key == "initial_states_file") {
      if (!v.is_string()) fail("sweep.initial_states_file", "must be a path");
      std::filesystem::path p = *v.value<std::string>();
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      s.states_file = p.string();
    } else {
      s.axes.push_back(read_axis(s, key, v));
    }
  }
  return states_given;
}

/// [perturb]: one family of Monte Carlo levels and the runs a level.
void read_perturb_table(const toml::table& pt, SweepConfig& s, bool states_given) {
  int runs = 0;
  for (auto&& [k, v] : pt) {
    const std::string key(k.str());
    if (key == "runs") {
      runs = int(whole(v, "perturb.runs", 1, 1000000));
    } else if (key == "theta0_std" || key == "fmax_std") {
      if (s.perturb != Perturb::none) fail("perturb." + key, "only one of theta0_std and fmax_std at a time");
      s.perturb = key == "theta0_std" ? Perturb::theta0 : Perturb::fmax;
      Axis a{key, axis_values(v, "perturb." + key), keys::Sweep::lane};
      for (double x : a.values)
        if (x < 0) fail("perturb." + key, "levels must be >= 0 (got " + num(x) + ")");
      s.axes.push_back(std::move(a));
    } else {
      fail("perturb." + key, "unknown key" + keys::did_you_mean(key, keys::names_of("perturb")) +
                                 " (want theta0_std, fmax_std, runs)");
    }
  }
  if (s.perturb == Perturb::none) fail("perturb", "needs theta0_std or fmax_std levels");
  if (states_given || !s.states_file.empty())
    fail("perturb.runs", "a Monte Carlo sweep takes perturb.runs, not initial states");
  s.states = runs > 0 ? runs : 20;
}

/// The grid's cells, checked without overflow against max_sweep_runs (runs too).
std::int64_t checked_cells(const SweepConfig& s) {
  std::int64_t cells = 1;
  for (const Axis& a : s.axes) {
    if (cells > max_sweep_runs / std::int64_t(a.values.size()))
      fail("sweep." + a.name, "makes more than " + std::to_string(max_sweep_runs) + " cells");
    cells *= std::int64_t(a.values.size());
  }
  if (cells > max_sweep_runs / s.states)
    fail("sweep.initial_states", "makes more than " + std::to_string(max_sweep_runs) + " runs (" +
                                     std::to_string(cells) + " cells x " + std::to_string(s.states) + ")");
  return cells;
}

}  // namespace

SweepConfig parse_sweep_config(const toml::table& doc, const std::string& base_dir) {
  for (auto&& [k, v] : doc) {
    const std::string key(k.str());
    if (key != "model" && key != "sweep" && key != "perturb" && key != "measure" && key != "rule")
      fail(key, "unknown table (want model, sweep, perturb, measure, rule)");
    if (!v.is_table()) fail(key, "must be a table");
  }
  SweepConfig s;
  read_run_tables(doc, s);
  const int N = s.base.model.feet;
  bool states_given = false;
  if (const toml::table* sw = doc.get_as<toml::table>("sweep"))
    states_given = read_sweep_table(*sw, s, base_dir);
  if (!s.states_file.empty()) {
    // a file of starts overrides a count (e.g. a preset's initial_states)
    std::string hash;
    s.state_theta = read_initial_states(s.states_file, N, s.state_y0, &hash);
    s.states = int(s.state_theta.size());
    s.inputs["sweep.initial_states_file"] = {{"file", s.states_file}, {"fnv1a64", hash}};
  }
  if (s.base.terrain == TerrainKind::profile)
    s.inputs["model.profile_file"] = {{"file", s.base.profile_file}, {"fnv1a64", s.base.profile.fnv1a64}};
  if (const toml::table* pt = doc.get_as<toml::table>("perturb")) read_perturb_table(*pt, s, states_given);
  const std::int64_t cells = checked_cells(s);
  // Every cell must resolve: a value that is fine alone may not be with another axis's
  // (l_min and l_max, a refused stiffness). Checked now, naming the cell, before anything
  // is written; a grid this large is checked cell by cell as its runs are made instead.
  const bool one_axis_cells = s.axes.size() <= 1;
  if (!one_axis_cells && cells <= 200000) {
    for (std::int64_t c = 0; c < cells; ++c) (void)s.cell(c);
  }
  s.id = next_sweep_id++;
  return s;
}

std::int64_t SweepConfig::cells() const {
  std::int64_t n = 1;
  for (const Axis& a : axes) n *= std::int64_t(a.values.size());
  return n;
}

std::vector<double> SweepConfig::coords(std::int64_t cell) const {
  std::vector<double> xs(axes.size());
  for (std::size_t i = axes.size(); i-- > 0;) {
    const std::int64_t n = std::int64_t(axes[i].values.size());
    xs[i] = axes[i].values[std::size_t(cell % n)];
    cell /= n;
  }
  return xs;
}

CellConfig SweepConfig::cell(std::int64_t c) const {
  const std::vector<double> xs = coords(c);
  CellConfig out;
  toml::table model = model_table, measure = measure_table, rule_t = rule_table;
  bool model_changed = false, measure_changed = false, rule_changed = false;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const std::string& name = axes[i].name;
    if (perturb != Perturb::none && i + 1 == axes.size()) {
      out.level = xs[i];  // the Monte Carlo level
    } else if (name.rfind("measure.", 0) == 0) {
      measure.insert_or_assign(name.substr(8), xs[i]);
      measure_changed = true;
    } else if (name.rfind("rule.", 0) == 0) {
      rule_t.insert_or_assign(name.substr(5), xs[i]);
      rule_changed = true;
    } else {
      model.insert_or_assign(name, xs[i]);
      model_changed = true;
    }
  }
  try {
    out.run = model_changed ? resolve_run(model, "model.", &base) : base;
    out.windows = model_changed || measure_changed
                      ? resolve_windows(&measure, out.run.t_end, out.run.sample_dt, out.run.model.feet)
                      : windows;
    out.rule = rule_changed ? resolve_rule(&rule_t) : rule;
  } catch (const ConfigError& e) {
    std::string where;
    for (std::size_t i = 0; i < axes.size(); ++i)
      where += (i ? ", " : "") + axes[i].name + " = " + num(xs[i]);
    throw ConfigError(std::string(e.what()) + " [cell " + where + "]");
  }
  return out;
}

std::int64_t SweepConfig::groups() const {
  std::int64_t g = 1;
  for (const Axis& a : axes)
    if (a.kind == keys::Sweep::group) g *= std::int64_t(a.values.size());
  return g;
}

std::int64_t SweepConfig::group_of(std::int64_t cell) const {
  std::int64_t g = 0, radix = 1;
  for (std::size_t i = axes.size(); i-- > 0;) {
    const std::int64_t n = std::int64_t(axes[i].values.size());
    if (axes[i].kind == keys::Sweep::group) {
      g += (cell % n) * radix;
      radix *= n;
    }
    cell /= n;
  }
  return g;
}

std::int64_t SweepConfig::first_cell_of_group(std::int64_t group) const {
  std::int64_t cell = 0, radix = 1;
  for (std::size_t i = axes.size(); i-- > 0;) {
    const std::int64_t n = std::int64_t(axes[i].values.size());
    if (axes[i].kind == keys::Sweep::group) {
      cell += (group % n) * radix;
      group /= n;
    }
    radix *= n;
  }
  return cell;
}

nlohmann::json SweepConfig::to_json() const {
  nlohmann::json ax = nlohmann::json::array();
  for (const Axis& a : axes) ax.push_back({{"name", a.name}, {"values", a.values}});
  nlohmann::json j = {{"kind", perturb == Perturb::none ? "grid" : "montecarlo"},
                      {"axes", ax},
                      {"model", model_json},
                      {"states_per_cell", states},
                      {"cells", cells()},
                      {"runs", runs()},
                      {"measure", analysis::to_json(windows)},
                      {"rule", analysis::to_json(rule)}};
  if (!states_file.empty()) j["initial_states_file"] = states_file;
  if (perturb != Perturb::none) j["perturb"] = perturb == Perturb::theta0 ? "theta0_std" : "fmax_std";
  return j;
}

}  // namespace podia
