#include "config/run_config.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

namespace podia {
namespace {

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

[[noreturn]] void fail(std::string_view where, std::string_view key, std::string_view what) {
  throw ConfigError("key '" + std::string(where) + std::string(key) + "': " + std::string(what));
}

/// Reads the keys of one table, remembering which were used, so leftovers are unknown keys.
class Reader {
 public:
  Reader(const toml::table& t, std::string_view where) : t_(t), where_(where) {}

  bool has(std::string_view key) const { return t_.contains(key); }

  double number(std::string_view key, double fallback) {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    used(key);
    if (!(n->is_integer() || n->is_floating_point())) fail(where_, key, "must be a number");
    return n->value<double>().value();
  }
  std::int64_t integer(std::string_view key, std::int64_t fallback) {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    used(key);
    if (n->is_floating_point()) {
      const double v = *n->value<double>();
      if (v != std::floor(v)) fail(where_, key, "must be a whole number (got " + fmt_num(v) + ")");
      return std::int64_t(v);
    }
    if (!n->is_integer()) fail(where_, key, "must be a whole number");
    return *n->value<std::int64_t>();
  }
  std::string text(std::string_view key, std::string fallback) {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    used(key);
    if (!n->is_string()) fail(where_, key, "must be a string");
    return *n->value<std::string>();
  }
  bool boolean(std::string_view key, bool fallback) {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    used(key);
    if (!n->is_boolean()) fail(where_, key, "must be true or false");
    return *n->value<bool>();
  }
  /// A number or a list of numbers.
  std::optional<std::vector<double>> numbers(std::string_view key) {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    used(key);
    std::vector<double> out;
    if (n->is_integer() || n->is_floating_point()) {
      out.push_back(*n->value<double>());
    } else if (const toml::array* a = n->as_array()) {
      for (const toml::node& e : *a) {
        if (!(e.is_integer() || e.is_floating_point())) fail(where_, key, "must be a list of numbers");
        out.push_back(*e.value<double>());
      }
    } else {
      fail(where_, key, "must be a number or a list of numbers");
    }
    return out;
  }
  void reject_unknown(const std::vector<std::pair<std::string_view, std::string_view>>& known) const {
    for (auto&& [k, v] : t_) {
      bool ok = false;
      for (auto&& kv : known) ok = ok || kv.first == k.str();
      if (!ok) fail(where_, k.str(), "unknown key");
    }
  }
  std::string_view where() const { return where_; }

 private:
  void used(std::string_view) {}
  const toml::table& t_;
  std::string_view where_;
};

void require(bool ok, std::string_view where, std::string_view key, const std::string& what) {
  if (!ok) fail(where, key, what);
}

}  // namespace

const std::vector<std::pair<std::string_view, std::string_view>>& model_keys() {
  static const std::vector<std::pair<std::string_view, std::string_view>> keys = {
      {"feet", "number of tube feet N (>= 1)"},
      {"spacing", "foot spacing d (0: point mass, tilt frozen)"},
      {"fmax", "F_max: one number, or a list of N (per foot)"},
      {"mg", "weight"},
      {"gamma", "damping ratio; mass mu = mg / gamma"},
      {"cx", "damping of x"},
      {"cy", "damping of y"},
      {"cb", "damping of the tilt beta"},
      {"l_min", "minimum foot length"},
      {"l_max", "maximum foot length (detach beyond)"},
      {"l_o", "rest length of the passive spring"},
      {"l_c", "length of peak push force"},
      {"kp", "passive stiffness"},
      {"dtheta", "step angle Delta_theta (rad)"},
      {"direction", "global direction e: 1 or -1"},
      {"tau", "recovery-stroke duration (>= 0)"},
      {"body_length", "body length D (default N d); I = 0.04 mu D^2"},
      {"y0", "initial height above the terrain at x = 0"},
      {"beta0", "initial tilt (default 0; atan(h/w) on stairs)"},
      {"theta0", "list of N initial foot angles (rad); default: drawn from seed"},
      {"seed", "seed of the initial-angle draw"},
      {"t_end", "end time"},
      {"dt", "base time step"},
      {"sample_dt", "output sampling interval (a multiple of dt)"},
      {"terrain", "flat | wavy | stairs"},
      {"wave_amplitude", "wavy: a in y = a sin(2 pi x / lambda)"},
      {"wave_length", "wavy: lambda"},
      {"stair_width", "stairs: tread width w"},
      {"stair_height", "stairs: riser height h"},
      {"events", "located (default) | step-end (first order, for comparison)"},
      {"max_events", "located events per lane per step"},
      {"stiffness", "refine (default) | refuse | off: what to do when dt breaks the bound"},
      {"stiffness_factor", "accuracy bound: dt <= factor * min(mu/c_x, mu/c_y, I/c_b)"},
      {"beta_max", "tilt backstop |beta| (failure clause d)"},
  };
  return keys;
}

toml::table parse_toml(std::string_view text, std::string_view origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << origin << ":" << e.source().begin.line << ": " << e.description();
    throw ConfigError(os.str());
  }
}

toml::table parse_toml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("config '" + path + "': cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_toml(ss.str(), path);
}

toml::table preset_table(std::string_view name, std::optional<std::string_view> text,
                         const std::vector<std::string_view>& known, std::string_view kind) {
  if (!text) {
    std::string names;
    for (auto n : known) names += (names.empty() ? "" : ", ") + std::string(n);
    throw ConfigError("--preset '" + std::string(name) + "': unknown " + std::string(kind) + " preset (known: " +
                      names + ")");
  }
  return parse_toml(*text, "preset " + std::string(name));
}

void merge_into(toml::table& into, const toml::table& from) {
  for (auto&& [k, v] : from) {
    if (const toml::table* sub = v.as_table()) {
      if (toml::table* mine = into.get_as<toml::table>(k)) {
        merge_into(*mine, *sub);
        continue;
      }
    }
    into.insert_or_assign(k, v);
  }
}

void apply_set(toml::table& into, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) throw ConfigError("--set '" + std::string(assignment) + "': expected key=value");
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  const std::string key(trim(assignment.substr(0, eq)));
  const std::string value(trim(assignment.substr(eq + 1)));
  if (key.empty()) throw ConfigError("--set '" + std::string(assignment) + "': empty key");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    // A bare word (terrain=wavy) is a string; anything else is a syntax error.
    bool word = !value.empty();
    for (char c : value) word = word && (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_');
    if (!word) throw ConfigError("key '" + key + "': value '" + value + "' is not valid TOML");
    parsed.insert_or_assign("v", value);
  }
  toml::table* t = &into;
  std::string_view rest = key;
  for (;;) {
    const auto dot = rest.find('.');
    if (dot == std::string_view::npos) break;
    const std::string part(rest.substr(0, dot));
    if (!t->contains(part)) t->insert_or_assign(part, toml::table{});
    t = t->get_as<toml::table>(part);
    if (!t) throw ConfigError("key '" + key + "': '" + part + "' is not a table");
    rest.remove_prefix(dot + 1);
  }
  t->insert_or_assign(std::string(rest), *parsed.get("v"));
}

double stiff_time(const Model& m) {
  double tf = std::numeric_limits<double>::infinity();
  const double mu = m.mu();
  if (m.cx > 0) tf = std::min(tf, mu / m.cx);
  if (m.cy > 0) tf = std::min(tf, mu / m.cy);
  if (m.inertia() > 0 && m.cb > 0) tf = std::min(tf, m.inertia() / m.cb);
  return tf;
}

int stiffness_refinement(const Model& m, double dt, StiffnessPolicy policy, double factor) {
  if (policy == StiffnessPolicy::off) return 0;
  const double bound = factor * stiff_time(m);
  if (dt <= bound) return 0;
  if (policy == StiffnessPolicy::refuse) {
    throw ConfigError("key 'dt': " + fmt_num(dt) + " breaks the stiffness bound dt <= " + fmt_num(factor) +
                      " * min(mu/c_x, mu/c_y, I/c_b) = " + fmt_num(bound) + " (mu = mg/gamma = " +
                      fmt_num(m.mu()) + "); use dt <= " + fmt_num(bound) + " or stiffness = \"refine\"");
  }
  int j = 0;
  while (std::ldexp(dt, -j) > bound && j < 20) ++j;
  return j;
}

std::int64_t whole_steps(double a, double dt, std::string_view key) {
  const double r = a / dt;
  const double n = std::round(r);
  if (n < 1 || std::abs(r - n) > 1e-9 * std::max(1.0, n))
    throw ConfigError("key '" + std::string(key) + "': " + fmt_num(a) + " must be a whole multiple of dt = " +
                      fmt_num(dt));
  return std::int64_t(n);
}

RunConfig resolve_run(const toml::table& table, std::string_view where) {
  Reader r(table, where);
  r.reject_unknown(model_keys());
  RunConfig c;
  Model& m = c.model;
  const std::int64_t feet = r.integer("feet", m.feet);
  require(feet >= 1 && feet <= 100000, where, "feet", "must be between 1 and 100000 (got " + std::to_string(feet) + ")");
  m.feet = int(feet);
  m.spacing = r.number("spacing", m.spacing);
  require(m.spacing >= 0, where, "spacing", "must be >= 0");
  m.mg = r.number("mg", m.mg);
  require(m.mg > 0, where, "mg", "must be > 0 (got " + fmt_num(m.mg) + ")");
  m.gamma = r.number("gamma", m.gamma);
  require(m.gamma > 0, where, "gamma", "must be > 0 (got " + fmt_num(m.gamma) + ")");
  m.cx = r.number("cx", m.cx);
  require(m.cx >= 0, where, "cx", "must be >= 0");
  m.cy = r.number("cy", m.cy);
  require(m.cy >= 0, where, "cy", "must be >= 0");
  m.cb = r.number("cb", m.cb);
  require(m.cb >= 0, where, "cb", "must be >= 0");
  m.l_min = r.number("l_min", m.l_min);
  m.l_max = r.number("l_max", m.l_max);
  m.l_o = r.number("l_o", m.l_o);
  m.l_c = r.number("l_c", m.l_c);
  require(m.l_min > 0, where, "l_min", "must be > 0");
  require(m.l_min < m.l_max, where, "l_min", "must be < l_max (got " + fmt_num(m.l_min) + " >= " + fmt_num(m.l_max) + ")");
  require(m.l_c > m.l_min && m.l_c < m.l_max, where, "l_c", "must lie strictly between l_min and l_max");
  m.kp = r.number("kp", m.kp);
  require(m.kp >= 0, where, "kp", "must be >= 0");
  m.dtheta = r.number("dtheta", m.dtheta);
  require(m.dtheta > 0 && m.dtheta < std::numbers::pi / 2, where, "dtheta", "must lie in (0, pi/2)");
  m.direction = r.number("direction", m.direction);
  require(m.direction == 1 || m.direction == -1, where, "direction", "must be 1 or -1");
  m.tau = r.number("tau", m.tau);
  require(m.tau >= 0, where, "tau", "must be >= 0 (got " + fmt_num(m.tau) + ")");
  m.body_length = r.number("body_length", m.feet * m.spacing);
  require(m.body_length >= 0, where, "body_length", "must be >= 0");

  const std::string terrain = r.text("terrain", "flat");
  const double a = r.number("wave_amplitude", 0.2), lambda = r.number("wave_length", 1.0);
  const double w = r.number("stair_width", 5.0), h = r.number("stair_height", 0.5);
  require(a >= 0, where, "wave_amplitude", "must be >= 0");
  require(lambda > 0, where, "wave_length", "must be > 0");
  require(w > 0, where, "stair_width", "must be > 0");
  require(h >= 0, where, "stair_height", "must be >= 0");
  if (terrain == "flat") {
    c.terrain = FlatTerrain{};
  } else if (terrain == "wavy") {
    c.terrain = WavyTerrain{a, lambda};
  } else if (terrain == "stairs") {
    c.terrain = StairsTerrain{w, h, 2 * m.l_max};
  } else {
    fail(where, "terrain", "must be flat, wavy or stairs (got '" + terrain + "')");
  }
  c.beta0 = r.number("beta0", terrain == "stairs" ? std::atan(h / w) : 0.0);
  require(std::abs(c.beta0) < std::numbers::pi / 2, where, "beta0", "must lie in (-pi/2, pi/2)");
  c.y0 = r.number("y0", c.y0);
  require(c.y0 > 0, where, "y0", "must be > 0 (got " + fmt_num(c.y0) + ")");

  auto fm = r.numbers("fmax");
  if (!fm) fm = std::vector<double>{1.0};
  if (fm->size() == 1) fm->assign(std::size_t(m.feet), fm->front());
  require(int(fm->size()) == m.feet, where, "fmax",
          "needs 1 or " + std::to_string(m.feet) + " values (got " + std::to_string(fm->size()) + ")");
  for (double v : *fm) require(v >= 0 && std::isfinite(v), where, "fmax", "values must be finite and >= 0");
  c.fmax = *fm;
  if (auto th = r.numbers("theta0")) {
    require(int(th->size()) == m.feet, where, "theta0",
            "needs " + std::to_string(m.feet) + " values (got " + std::to_string(th->size()) + ")");
    for (double v : *th) require(std::abs(v) < std::numbers::pi / 2, where, "theta0", "angles must lie in (-pi/2, pi/2)");
    c.theta0 = *th;
  }
  const std::int64_t seed = r.integer("seed", 0);
  require(seed >= 0, where, "seed", "must be >= 0");
  c.seed = std::uint64_t(seed);

  c.t_end = r.number("t_end", c.t_end);
  require(c.t_end > 0 && std::isfinite(c.t_end), where, "t_end", "must be > 0 (got " + fmt_num(c.t_end) + ")");
  c.dt = r.number("dt", c.dt);
  require(c.dt > 0 && std::isfinite(c.dt), where, "dt", "must be > 0 (got " + fmt_num(c.dt) + ")");
  require(c.dt <= c.t_end, where, "dt", "must be <= t_end");
  c.sample_dt = r.number("sample_dt", std::max(c.sample_dt, c.dt));
  require(c.sample_dt > 0, where, "sample_dt", "must be > 0 (got " + fmt_num(c.sample_dt) + ")");
  whole_steps(c.t_end, c.dt, std::string(where) + "t_end");
  whole_steps(c.sample_dt, c.dt, std::string(where) + "sample_dt");

  const std::string events = r.text("events", "located");
  require(events == "located" || events == "step-end", where, "events", "must be located or step-end");
  c.step.locate = events == "located";
  const std::int64_t me = r.integer("max_events", c.step.max_events);
  require(me >= 1 && me <= 1000, where, "max_events", "must be between 1 and 1000");
  c.step.max_events = int(me);
  c.step.beta_max = r.number("beta_max", c.step.beta_max);
  require(c.step.beta_max > 0, where, "beta_max", "must be > 0");
  const std::string stiff = r.text("stiffness", "refine");
  if (stiff == "refine") c.stiffness = StiffnessPolicy::refine;
  else if (stiff == "refuse") c.stiffness = StiffnessPolicy::refuse;
  else if (stiff == "off") c.stiffness = StiffnessPolicy::off;
  else fail(where, "stiffness", "must be refine, refuse or off (got '" + stiff + "')");
  c.stiffness_factor = r.number("stiffness_factor", c.stiffness_factor);
  require(c.stiffness_factor > 0, where, "stiffness_factor", "must be > 0");
  // A refused run is refused here, before anything is written.
  stiffness_refinement(m, c.dt, c.stiffness, c.stiffness_factor);
  return c;
}

nlohmann::json to_json(const RunConfig& c) {
  const Model& m = c.model;
  nlohmann::json j = {
      {"feet", m.feet}, {"spacing", m.spacing}, {"fmax", c.fmax}, {"mg", m.mg}, {"gamma", m.gamma},
      {"cx", m.cx}, {"cy", m.cy}, {"cb", m.cb}, {"l_min", m.l_min}, {"l_max", m.l_max}, {"l_o", m.l_o},
      {"l_c", m.l_c}, {"kp", m.kp}, {"dtheta", m.dtheta}, {"direction", m.direction}, {"tau", m.tau},
      {"body_length", m.body_length}, {"y0", c.y0}, {"beta0", c.beta0}, {"seed", c.seed},
      {"t_end", c.t_end}, {"dt", c.dt}, {"sample_dt", c.sample_dt}, {"terrain", terrain_name(c.terrain)},
      {"events", c.step.locate ? "located" : "step-end"}, {"max_events", c.step.max_events},
      {"beta_max", c.step.beta_max},
      {"stiffness", c.stiffness == StiffnessPolicy::refine ? "refine"
                    : c.stiffness == StiffnessPolicy::refuse ? "refuse" : "off"},
      {"stiffness_factor", c.stiffness_factor}};
  if (c.theta0) j["theta0"] = *c.theta0;
  if (const auto* wv = std::get_if<WavyTerrain>(&c.terrain)) {
    j["wave_amplitude"] = wv->amplitude;
    j["wave_length"] = wv->wavelength;
  }
  if (const auto* st = std::get_if<StairsTerrain>(&c.terrain)) {
    j["stair_width"] = st->width;
    j["stair_height"] = st->height_;
  }
  return j;
}

}  // namespace podia
