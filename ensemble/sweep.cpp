#include "ensemble/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>

#include "ensemble/random.hpp"
#include "ensemble/simulate.hpp"
#include "presets/presets.hpp"

namespace podia {
namespace {

using Setter = std::function<void(RunConfig&, double)>;

/// Model keys a grid axis may sweep, and how a value lands in a RunConfig. The foot count,
/// terrain and time grid are shared by a whole sweep, so they cannot be axes.
const std::map<std::string, Setter>& axis_setters() {
  static const std::map<std::string, Setter> s = {
      {"spacing", [](RunConfig& c, double v) { c.model.spacing = v; }},
      {"fmax", [](RunConfig& c, double v) { c.fmax.assign(c.fmax.size(), v); }},
      {"mg", [](RunConfig& c, double v) { c.model.mg = v; }},
      {"gamma", [](RunConfig& c, double v) { c.model.gamma = v; }},
      {"cx", [](RunConfig& c, double v) { c.model.cx = v; }},
      {"cy", [](RunConfig& c, double v) { c.model.cy = v; }},
      {"cb", [](RunConfig& c, double v) { c.model.cb = v; }},
      {"l_min", [](RunConfig& c, double v) { c.model.l_min = v; }},
      {"l_max", [](RunConfig& c, double v) { c.model.l_max = v; }},
      {"l_o", [](RunConfig& c, double v) { c.model.l_o = v; }},
      {"l_c", [](RunConfig& c, double v) { c.model.l_c = v; }},
      {"kp", [](RunConfig& c, double v) { c.model.kp = v; }},
      {"dtheta", [](RunConfig& c, double v) { c.model.dtheta = v; }},
      {"direction", [](RunConfig& c, double v) { c.model.direction = v; }},
      {"tau", [](RunConfig& c, double v) { c.model.tau = v; }},
      {"body_length", [](RunConfig& c, double v) { c.model.body_length = v; }},
      {"y0", [](RunConfig& c, double v) { c.y0 = v; }},
      {"beta0", [](RunConfig& c, double v) { c.beta0 = v; }},
  };
  return s;
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw ConfigError("key '" + key + "': " + what);
}

double number(const toml::node& n, const std::string& key) {
  if (!(n.is_integer() || n.is_floating_point())) fail(key, "must be a number");
  return *n.value<double>();
}

/// `{from, to, steps}` or a list of numbers.
std::vector<double> axis_values(const toml::node& n, const std::string& key) {
  std::vector<double> v;
  if (const toml::table* t = n.as_table()) {
    for (auto&& [k, x] : *t)
      if (k.str() != "from" && k.str() != "to" && k.str() != "steps") fail(key + "." + std::string(k.str()), "unknown key");
    if (!t->contains("from") || !t->contains("to") || !t->contains("steps")) fail(key, "needs from, to and steps");
    const double from = number(*t->get("from"), key + ".from"), to = number(*t->get("to"), key + ".to");
    const toml::node& sn = *t->get("steps");
    if (!sn.is_integer()) fail(key + ".steps", "must be a whole number");
    const std::int64_t steps = *sn.value<std::int64_t>();
    if (steps < 1) fail(key + ".steps", "must be >= 1 (got " + std::to_string(steps) + ")");
    if (steps > 1000000) fail(key + ".steps", "is too large");
    for (std::int64_t i = 0; i < steps; ++i) v.push_back(steps == 1 ? from : from + (to - from) * double(i) / double(steps - 1));
  } else if (const toml::array* a = n.as_array()) {
    for (const toml::node& e : *a) v.push_back(number(e, key));
    if (v.empty()) fail(key, "is an empty axis");
  } else {
    v.push_back(number(n, key));
  }
  for (double x : v)
    if (!std::isfinite(x)) fail(key, "values must be finite");
  return v;
}

/// Reads a table of numbers into a JSON object for from_json of Windows / Rule, rejecting
/// keys the defaults do not have.
nlohmann::json numbers_table(const toml::table& t, const nlohmann::json& defaults, const std::string& where) {
  nlohmann::json j = defaults;
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    if (!defaults.contains(key)) fail(where + "." + key, "unknown key");
    j[key] = number(v, where + "." + key);
  }
  return j;
}

std::vector<std::vector<double>> read_states(const std::string& path, int feet, std::vector<double>& y0) {
  std::ifstream in(path);
  if (!in) fail("sweep.initial_states_file", "cannot read '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) fail("sweep.initial_states_file", "'" + path + "' is empty");
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
      head.push_back(c);
    }
  }
  int y0_col = -1;
  std::vector<int> theta_col(std::size_t(feet), -1);
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == "y0") {
      y0_col = int(i);
      continue;
    }
    bool ok = head[i].rfind("theta_", 0) == 0;
    int n = -1;
    if (ok) {
      try {
        n = std::stoi(head[i].substr(6));
      } catch (...) {
        ok = false;
      }
    }
    if (!ok || n < 0 || n >= feet)
      fail("sweep.initial_states_file", path + ": unexpected column '" + head[i] + "' (want theta_0..theta_" +
                                            std::to_string(feet - 1) + " and optional y0)");
    theta_col[std::size_t(n)] = int(i);
  }
  for (int n = 0; n < feet; ++n)
    if (theta_col[std::size_t(n)] < 0) fail("sweep.initial_states_file", path + ": missing column theta_" + std::to_string(n));
  std::vector<std::vector<double>> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      try {
        std::size_t used = 0;
        cells.push_back(std::stod(c, &used));
      } catch (...) {
        fail("sweep.initial_states_file", path + ":" + std::to_string(lineno) + ": '" + c + "' is not a number");
      }
    }
    if (cells.size() != head.size())
      fail("sweep.initial_states_file", path + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
                                            " columns, the header has " + std::to_string(head.size()));
    std::vector<double> th(static_cast<std::size_t>(feet));
    for (int n = 0; n < feet; ++n) {
      th[std::size_t(n)] = cells[std::size_t(theta_col[std::size_t(n)])];
      if (std::abs(th[std::size_t(n)]) >= std::numbers::pi / 2)
        fail("sweep.initial_states_file", path + ":" + std::to_string(lineno) + ": angles must lie in (-pi/2, pi/2)");
    }
    rows.push_back(th);
    if (y0_col >= 0) y0.push_back(cells[std::size_t(y0_col)]);
  }
  if (rows.empty()) fail("sweep.initial_states_file", "'" + path + "' has no initial states");
  return rows;
}

}  // namespace

toml::table sweep_table(const std::string& preset, const std::string& file, const std::vector<std::string>& sets) {
  toml::table t;
  if (!preset.empty()) t = preset_table(preset, presets::sweep_preset(preset), presets::sweep_preset_names(), "sweep");
  if (!file.empty()) merge_into(t, parse_toml_file(file));
  // Remember the order the axes were written in (toml++ keeps keys sorted) before --set
  // replaces nodes and their source positions.
  if (toml::table* sw = t.get_as<toml::table>("sweep"); sw && !sw->contains("order")) {
    std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, std::string>> pos;
    for (auto&& [k, v] : *sw) {
      const std::string key(k.str());
      if (key == "initial_states" || key == "initial_states_file") continue;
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

SweepSpec parse_sweep(const toml::table& doc, const std::string& base_dir) {
  for (auto&& [k, v] : doc) {
    const std::string key(k.str());
    if (key != "model" && key != "sweep" && key != "perturb" && key != "measure" && key != "rule")
      fail(key, "unknown table (want model, sweep, perturb, measure, rule)");
    if (!v.is_table()) fail(key, "must be a table");
  }
  SweepSpec s;
  // [model], optionally starting from a run preset
  toml::table model;
  if (const toml::table* m = doc.get_as<toml::table>("model")) {
    if (const toml::node* p = m->get("preset")) {
      if (!p->is_string()) fail("model.preset", "must be a string");
      const auto text = presets::run_preset(*p->value<std::string>());
      if (!text) fail("model.preset", "unknown run preset '" + *p->value<std::string>() + "'");
      model = parse_toml(*text, "preset");
    }
    toml::table rest = *m;
    rest.erase("preset");
    merge_into(model, rest);
  }
  s.base = resolve_run(model, "model.");
  s.model_json = podia::to_json(s.base);
  const int N = s.base.model.feet;

  // [sweep]
  bool states_given = false;
  if (const toml::table* sw = doc.get_as<toml::table>("sweep")) {
    // toml++ iterates keys alphabetically; axes follow `order` (which sweep_table fills with
    // the order they were written in), then any other axis alphabetically.
    std::vector<std::string> order;
    if (const toml::node* o = sw->get("order")) {
      const toml::array* a = o->as_array();
      if (!a) fail("sweep.order", "must be a list of axis names");
      for (const toml::node& e : *a) {
        if (!e.is_string()) fail("sweep.order", "must be a list of axis names");
        const std::string name = *e.value<std::string>();
        if (!sw->contains(name)) fail("sweep.order", "names '" + name + "', which is not an axis");
        order.push_back(name);
      }
    }
    std::vector<std::pair<std::string, const toml::node*>> items;
    for (const std::string& name : order) items.emplace_back(name, sw->get(name));
    for (auto&& [k, v] : *sw)
      if (k.str() != "order" && std::find(order.begin(), order.end(), std::string(k.str())) == order.end())
        items.emplace_back(std::string(k.str()), &v);
    for (auto&& [key, vp] : items) {
      const toml::node& v = *vp;
      if (key == "initial_states") {
        if (!v.is_integer() || *v.value<std::int64_t>() < 1) fail("sweep.initial_states", "must be a whole number >= 1");
        s.states = int(*v.value<std::int64_t>());
        states_given = true;
        continue;
      }
      if (key == "order") continue;
      if (key == "initial_states_file") {
        if (!v.is_string()) fail("sweep.initial_states_file", "must be a path");
        std::filesystem::path p = *v.value<std::string>();
        if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
        s.states_file = p.string();
        continue;
      }
      if (!axis_setters().count(key)) {
        bool model_key = false;
        for (auto&& kv : model_keys()) model_key = model_key || kv.first == key;
        fail("sweep." + key, model_key ? "cannot be swept (shared by every run of a sweep)" : "unknown axis");
      }
      Axis a{key, axis_values(v, "sweep." + key)};
      // Every value must make a valid model: check each one as [model] would.
      for (double x : a.values) {
        toml::table probe = model;
        probe.insert_or_assign(key, x);
        try {
          resolve_run(probe, "model.");
        } catch (const ConfigError& e) {
          fail("sweep." + key, "value " + num(x) + " is invalid: " + e.what());
        }
      }
      s.axes.push_back(std::move(a));
    }
  }
  if (!s.states_file.empty()) {
    // a file of starts overrides a count (e.g. a preset's initial_states)
    s.state_theta = read_states(s.states_file, N, s.state_y0);
    s.states = int(s.state_theta.size());
    for (double y : s.state_y0)
      if (!(y > 0)) fail("sweep.initial_states_file", "y0 values must be > 0");
  }

  // [perturb]
  if (const toml::table* pt = doc.get_as<toml::table>("perturb")) {
    int runs = 0;
    for (auto&& [k, v] : *pt) {
      const std::string key(k.str());
      if (key == "runs") {
        if (!v.is_integer() || *v.value<std::int64_t>() < 1) fail("perturb.runs", "must be a whole number >= 1");
        runs = int(*v.value<std::int64_t>());
      } else if (key == "theta0_std" || key == "fmax_std") {
        if (s.perturb != Perturb::none) fail("perturb." + key, "only one of theta0_std and fmax_std at a time");
        s.perturb = key == "theta0_std" ? Perturb::theta0 : Perturb::fmax;
        Axis a{key, axis_values(v, "perturb." + key)};
        for (double x : a.values)
          if (x < 0) fail("perturb." + key, "levels must be >= 0");
        s.axes.push_back(std::move(a));
      } else {
        fail("perturb." + key, "unknown key (want theta0_std, fmax_std, runs)");
      }
    }
    if (s.perturb == Perturb::none) fail("perturb", "needs theta0_std or fmax_std levels");
    if (states_given || !s.states_file.empty()) fail("perturb.runs", "a Monte Carlo sweep takes perturb.runs, not initial states");
    s.states = runs > 0 ? runs : 20;
  }

  // [measure], [rule]. Default windows are the paper's for t_end = 100 ([80, 100] and [50, 100]),
  // scaled to other end times: the last fifth, and the second half.
  s.windows = default_windows(s.base.t_end);
  if (const toml::table* m = doc.get_as<toml::table>("measure"))
    s.windows = numbers_table(*m, analysis::to_json(s.windows), "measure").get<analysis::Windows>();
  if (const toml::table* r = doc.get_as<toml::table>("rule"))
    s.rule = numbers_table(*r, analysis::to_json(analysis::Rule{}), "rule").get<analysis::Rule>();
  const analysis::Windows& w = s.windows;
  const double T = s.base.t_end;
  auto window = [&](const char* name, double from, double to) {
    if (!(from >= 0 && from < to && to <= T + 1e-9))
      fail(std::string("measure.") + name, "window [" + num(from) + ", " + num(to) + "] must lie inside [0, t_end = " + num(T) + "]");
  };
  window("metric_from", w.metric_from, w.metric_to);
  window("spectrum_from", w.spectrum_from, w.spectrum_to);
  window("stroke_from", w.stroke_from, w.stroke_to);
  if (!(w.sample_dt > 0)) fail("measure.sample_dt", "must be > 0");
  whole_steps(w.sample_dt, s.base.dt, "measure.sample_dt");

  // A refused stiffness is refused now, naming the cell, before anything is written.
  if (s.base.stiffness == StiffnessPolicy::refuse) {
    for (std::int64_t c = 0; c < s.cells(); ++c) {
      RunConfig rc = s.base;
      const auto xs = s.coords(c);
      for (std::size_t i = 0; i < s.axes.size(); ++i)
        if (axis_setters().count(s.axes[i].name)) axis_setters().at(s.axes[i].name)(rc, xs[i]);
      try {
        stiffness_refinement(rc.model, rc.dt, rc.stiffness, rc.stiffness_factor);
      } catch (const ConfigError& e) {
        std::string where;
        for (std::size_t i = 0; i < s.axes.size(); ++i) where += (i ? ", " : "") + s.axes[i].name + " = " + num(xs[i]);
        throw ConfigError(std::string(e.what()) + " [cell " + where + "]");
      }
    }
  }
  return s;
}

std::int64_t SweepSpec::cells() const {
  std::int64_t n = 1;
  for (const Axis& a : axes) n *= std::int64_t(a.values.size());
  return n;
}

std::vector<double> SweepSpec::coords(std::int64_t cell) const {
  std::vector<double> xs(axes.size());
  for (std::size_t i = axes.size(); i-- > 0;) {
    const std::int64_t n = std::int64_t(axes[i].values.size());
    xs[i] = axes[i].values[std::size_t(cell % n)];
    cell /= n;
  }
  return xs;
}

RunInput SweepSpec::make(std::int64_t run) const {
  const std::int64_t cell = run / states;
  const std::int64_t state = run % states;
  RunConfig c = base;
  const auto xs = coords(cell);
  double level = 0.0;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (axis_setters().count(axes[i].name)) axis_setters().at(axes[i].name)(c, xs[i]);
    else level = xs[i];  // the perturbation level
  }
  std::vector<double> theta;
  if (!state_theta.empty()) {
    theta = state_theta[std::size_t(state)];
    if (!state_y0.empty()) c.y0 = state_y0[std::size_t(state)];
  } else {
    // grid: state k is the k-th draw; Monte Carlo: every run perturbs the base start (draw 0)
    theta = initial_angles(c, perturb == Perturb::none ? std::uint64_t(state) : 0);
  }
  const std::uint64_t key = std::uint64_t(run);
  if (perturb == Perturb::theta0) {
    const double theta_max = std::numbers::pi / 3, lim = std::numbers::pi / 2 - 0.05;
    for (std::size_t n = 0; n < theta.size(); ++n)
      theta[n] = std::clamp(theta[n] + level * theta_max * random::normal(c.seed, key, random::theta_noise, n), -lim, lim);
  } else if (perturb == Perturb::fmax) {
    for (std::size_t n = 0; n < c.fmax.size(); ++n)
      c.fmax[n] = std::max(0.0, c.fmax[n] * (1.0 + level * random::normal(c.seed, key, random::fmax_noise, n)));
  }
  RunInput in;
  in.model = c.model;
  in.initial = initial_instance(c.model, c.terrain, c.y0, c.beta0, theta, c.fmax);
  in.refine = stiffness_refinement(c.model, c.dt, c.stiffness, c.stiffness_factor);
  return in;
}

analysis::Windows default_windows(double t_end) {
  analysis::Windows w;
  w.metric_from = 0.8 * t_end;
  w.metric_to = t_end;
  w.spectrum_from = w.stroke_from = 0.5 * t_end;
  w.spectrum_to = w.stroke_to = t_end;
  return w;
}

EngineConfig engine_config(const RunConfig& c, const analysis::Windows& w, const analysis::Rule& r) {
  EngineConfig e;
  e.feet = c.model.feet;
  e.terrain = c.terrain;
  e.step = c.step;
  e.dt = c.dt;
  e.t_end = c.t_end;
  e.windows = w;
  e.rule = r;
  e.step.beta_max = r.beta_max;
  return e;
}

EngineConfig SweepSpec::engine() const { return engine_config(base, windows, rule); }

nlohmann::json SweepSpec::to_json() const {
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
