#include "config/run_config.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <type_traits>
#include <utility>

#include "io/io.hpp"
#include "kernels/random.hpp"   // the rough ground's draws
#include "presets/presets.hpp"  // presets::joined

namespace podia {
namespace {

// The helpers the lists' `check` column is written with.
using keys::between;
using keys::choice;
using keys::closed;
using keys::ge;
using keys::gt;
using keys::open;
using keys::sign;

std::string fmt_num(double v) { return keys::number_text(v); }

[[noreturn]] void fail(std::string_view where, std::string_view key, std::string_view what) {
  throw ConfigError("key '" + std::string(where) + std::string(key) + "': " + std::string(what));
}

/// A TOML node as a number, or a ConfigError naming the key.
double number_of(const toml::node& n, std::string_view where, std::string_view key) {
  if (!(n.is_integer() || n.is_floating_point())) fail(where, key, "must be a number");
  return *n.value<double>();
}

/// Reads the keys of one table into typed members, checking each against its row's check;
/// whatever is left over is an unknown key.
class Reader {
 public:
  Reader(const toml::table& t, std::string_view where) : t_(t), where_(where) {}

  bool has(std::string_view key) const { return t_.contains(key); }
  std::string_view where() const { return where_; }
  std::string dotted(std::string_view key) const { return std::string(where_) + std::string(key); }

  void read(std::string_view key, const keys::Check& check, double& v) {
    if (const toml::node* n = t_.get(key)) {
      v = number_of(*n, where_, key);
      keys::require_value(dotted(key), check, v);
    }
  }
  void read(std::string_view key, const keys::Check& check, int& v) {
    std::int64_t w = v;
    read_whole(key, check, w);
    v = int(w);
  }
  void read(std::string_view key, const keys::Check& check, std::uint64_t& v) {
    std::int64_t w = std::int64_t(v);
    read_whole(key, check, w);
    v = std::uint64_t(w);
  }
  /// A number (every foot's) or a list of numbers; the length is checked by the caller.
  void read(std::string_view key, const keys::Check&, std::string& v) {
    if (const toml::node* n = t_.get(key)) {
      if (!n->is_string()) fail(where_, key, "must be a path (a string)");
      v = *n->value<std::string>();
    }
  }
  void read(std::string_view key, const keys::Check& check, std::vector<double>& v) {
    const toml::node* n = t_.get(key);
    if (!n) return;
    v.clear();
    if (n->is_integer() || n->is_floating_point()) {
      v.push_back(*n->value<double>());
    } else if (const toml::array* a = n->as_array()) {
      for (const toml::node& e : *a) {
        if (!(e.is_integer() || e.is_floating_point())) fail(where_, key, "must be a list of numbers");
        v.push_back(*e.value<double>());
      }
    } else {
      fail(where_, key, "must be a number or a list of numbers");
    }
    for (double x : v) keys::require_value(dotted(key), check, x);
  }
  void read(std::string_view key, const keys::Check& check, std::optional<std::vector<double>>& v) {
    if (!has(key)) return;
    v.emplace();
    read(key, check, *v);
  }
  template <class E>
  requires std::is_enum_v<E>
  void read(std::string_view key, const keys::Check& check, E& v) {
    const toml::node* n = t_.get(key);
    if (!n) return;
    if (!n->is_string()) fail(where_, key, "must be " + check.describe());
    const std::string word = *n->value<std::string>();
    const int i = check.choice_index(word);
    if (i < 0) fail(where_, key, "must be " + check.describe() + " (got '" + word + "')");
    v = E(i);
  }

  /// Every key of the table must be one of `known`.
  void reject_unknown(const std::vector<const keys::Key*>& known, std::string_view hint = {}) const {
    for (auto&& [k, v] : t_) {
      bool ok = false;
      for (const keys::Key* key : known) ok = ok || key->name == k.str();
      if (!ok) {
        // a key that lives in another table is named there
        for (const keys::Key& other : keys::table())
          if (other.name == k.str() && other.table != "sweep" && other.table != "perturb")
            fail(where_, k.str(), "unknown key here (it is " + other.dotted() + ")");
        std::vector<std::string_view> names;
        for (const keys::Key* key : known) names.push_back(key->name);
        fail(where_, k.str(), "unknown key" + keys::did_you_mean(k.str(), names) + std::string(hint));
      }
    }
  }

 private:
  void read_whole(std::string_view key, const keys::Check& check, std::int64_t& v) {
    const toml::node* n = t_.get(key);
    if (!n) return;
    double d;
    if (n->is_integer()) {
      const std::int64_t i = *n->value<std::int64_t>();
      // compared in long double, exact for every int64 on x86-64 (a double would round 2^53 + 1)
      const long double li = i;
      const bool ok = (check.lo_open ? li > check.lo : li >= check.lo) &&
                      (check.hi_open ? li < check.hi : li <= check.hi);
      if (!ok) fail(where_, key, "must be " + check.describe() + " (got " + std::to_string(i) + ")");
      v = i;
      return;
    }
    d = number_of(*n, where_, key);
    keys::require_value(dotted(key), check, d);
    if (d != std::floor(d)) fail(where_, key, "must be a whole number (got " + fmt_num(d) + ")");
    v = std::int64_t(d);
  }

  const toml::table& t_;
  std::string_view where_;
};

void require(bool ok, std::string_view where, std::string_view key, const std::string& what) {
  if (!ok) fail(where, key, what);
}

/// A key's member as JSON.
nlohmann::json json_of(double v, const keys::Check&) { return v; }
nlohmann::json json_of(int v, const keys::Check&) { return v; }
nlohmann::json json_of(std::uint64_t v, const keys::Check&) { return v; }
nlohmann::json json_of(const std::vector<double>& v, const keys::Check&) { return v; }
nlohmann::json json_of(const std::string& v, const keys::Check&) { return v; }
template <class E>
requires std::is_enum_v<E> nlohmann::json json_of(E v, const keys::Check& check) {
  return std::string(check.choice_name(int(v)));
}
/// Sets j[key] (an unset optional, such as drawn initial angles, is left out).
template <class V>
void json_into(nlohmann::json& j, const char* key, const V& v, const keys::Check& check) {
  j[key] = json_of(v, check);
}
void json_into(nlohmann::json& j, const char* key, const std::optional<std::vector<double>>& v,
               const keys::Check&) {
  if (v) j[key] = *v;
}

}  // namespace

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
  return parse_toml(io::read_input(path, "the config", io::kConfigBytes), path);
}

toml::table preset_table(std::string_view name, std::optional<std::string_view> text,
                         const std::vector<std::string_view>& known, std::string_view kind) {
  if (!text) {
    throw ConfigError("--preset '" + std::string(name) + "': unknown " + std::string(kind) + " preset" +
                      keys::did_you_mean(name, known) + " (known: " + presets::joined(known) + ")");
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
  if (eq == std::string_view::npos)
    throw ConfigError("--set '" + std::string(assignment) + "': expected key=value");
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
  // exactly one value: "4\nseed = 3" would set a second key behind the first one's back
  if (parsed.size() != 1)
    throw ConfigError("key '" + key + "': value '" + value +
                      "' is more than one TOML value (give exactly one)");
  // the dotted path; a "quoted" part may hold dots (sweep."rule.beta_max")
  std::vector<std::string> parts;
  std::string part;
  bool quoted = false;
  for (char ch : key) {
    if (ch == '"')
      quoted = !quoted;
    else if (ch == '.' && !quoted)
      parts.push_back(std::exchange(part, {}));
    else
      part += ch;
  }
  if (quoted) throw ConfigError("--set '" + std::string(assignment) + "': unbalanced quote in the key");
  parts.push_back(part);
  toml::table* t = &into;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!t->contains(parts[i])) t->insert_or_assign(parts[i], toml::table{});
    t = t->get_as<toml::table>(parts[i]);
    if (!t) throw ConfigError("key '" + key + "': '" + parts[i] + "' is not a table");
  }
  if (parts.back().empty()) throw ConfigError("--set '" + std::string(assignment) + "': empty key");
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

double stiff_time(const Model& m) {
  double tf = std::numeric_limits<double>::infinity();
  const double mu = m.mu();
  if (m.cx > 0) tf = std::min(tf, mu / m.cx);
  if (m.cy > 0) tf = std::min(tf, mu / m.cy);
  if (m.inertia() > 0 && m.cb > 0) tf = std::min(tf, m.inertia() / m.cb);
  return tf;
}

double spring_time(const Model& m) {
  if (!(m.kp > 0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(m.mu() / (double(m.feet) * m.kp));
}

double stiff_time(const RunConfig& c) {
  return c.scheme == Scheme::rk4 ? stiff_time(c.model) : spring_time(c.model);
}

namespace {

int refinement(const Model& m, double dt, StiffnessPolicy policy, double factor, double time,
               std::string_view what) {
  if (policy == StiffnessPolicy::off) return 0;
  const double bound = factor * time;
  if (dt <= bound) return 0;
  if (policy == StiffnessPolicy::refuse) {
    throw ConfigError("key 'dt': " + fmt_num(dt) + " breaks the stiffness bound dt <= " + fmt_num(factor) +
                      " * " + std::string(what) + " = " + fmt_num(bound) + " (mu = mg/gamma = " +
                      fmt_num(m.mu()) + "); use dt <= " + fmt_num(bound) + " or stiffness = \"refine\"");
  }
  int j = 0;
  while (std::ldexp(dt, -j) > bound && j < max_refinement) ++j;
  if (std::ldexp(dt, -j) > bound)
    throw ConfigError("key 'dt': " + fmt_num(dt) + " would need more than 2^" +
                      std::to_string(max_refinement) + " sub-steps to meet the stiffness bound " +
                      fmt_num(bound) + " (mu = mg/gamma = " + fmt_num(m.mu()) +
                      "); use stiffness = \"off\" to run anyway");
  return j;
}

}  // namespace

int stiffness_refinement(const Model& m, double dt, StiffnessPolicy policy, double factor) {
  return refinement(m, dt, policy, factor, stiff_time(m), "min(mu/c_x, mu/c_y, I/c_b)");
}

int stiffness_refinement(const RunConfig& c) {
  if (c.scheme == Scheme::rk4) return stiffness_refinement(c.model, c.dt, c.stiffness, c.stiffness_factor);
  return refinement(c.model, c.dt, c.stiffness, c.stiffness_factor, spring_time(c.model),
                    "sqrt(mu / (N k_p)) (scheme etd4)");
}

double run_steps(double a, double dt, std::string_view key) {
  const double r = a / dt;
  if (!(r <= max_run_steps))
    throw ConfigError("key '" + std::string(key) + "': " + fmt_num(a) + " is " + fmt_num(r) +
                      " steps of dt = " + fmt_num(dt) + ", more than a run may take (" +
                      fmt_num(max_run_steps) + ")");
  return r;
}

namespace {

using Table = std::shared_ptr<const std::vector<double>>;

/// Rough-ground tables already made, by the parameters that made them (never by a file's
/// path: a file is read again by every resolve_run): a sweep resolves a config per cell and
/// makes a terrain per run, and they share one table.
std::pair<Table, Table> cached(const std::string& key, const std::function<std::pair<Table, Table>()>& make) {
  static std::mutex m;
  static std::map<std::string, std::pair<Table, Table>> tables;
  std::lock_guard<std::mutex> lock(m);
  if (auto it = tables.find(key); it != tables.end()) return it->second;
  auto made = make();
  tables.emplace(key, made);
  return made;
}

/// Reads a profile file (once, through io::read_input): rows "x,y" (blank lines and lines
/// starting with '#' skipped, and one header line "x,y"), finite numbers, x strictly
/// increasing, at least 2 rows. A read error is an io::IoError; every problem with the content
/// a ConfigError naming the key, the file and the line.
GroundProfile read_profile(const std::string& path, std::string_view where) {
  const std::string key = std::string(where) + "profile_file";
  auto bad = [&](std::size_t line, const std::string& what) {
    throw ConfigError("key '" + key + "': " + path +
                      (line ? " line " + std::to_string(line) : std::string()) + ": " + what);
  };
  if (path.empty()) throw ConfigError("key '" + key + "': terrain \"profile\" needs a profile_file");
  const std::string bytes = io::read_input(path, key, io::kDataBytes);
  std::istringstream in(bytes);
  auto xs = std::make_shared<std::vector<double>>(), ys = std::make_shared<std::vector<double>>();
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos || text[text.find_first_not_of(" \t")] == '#')
      continue;
    std::vector<std::string> cells;
    std::stringstream ss(text);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (text.back() == ',') cells.push_back("");
    if (cells.size() != 2) bad(line, "needs 2 columns x,y (got " + std::to_string(cells.size()) + ")");
    auto trim = [](std::string s) {
      const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    const std::string cx = trim(cells[0]), cy = trim(cells[1]);
    if (xs->empty() && cx == "x" && cy == "y") continue;  // the header
    double v[2];
    for (int k = 0; k < 2; ++k) {
      const std::string& c = k == 0 ? cx : cy;
      std::size_t used = 0;
      try {
        v[k] = std::stod(c, &used);
      } catch (const std::exception&) {
        used = std::string::npos;
      }
      if (used != c.size() || c.empty()) bad(line, "'" + c + "' is not a number");
      if (!std::isfinite(v[k])) bad(line, "'" + c + "' is not finite");
    }
    if (!xs->empty() && !(v[0] > xs->back()))
      bad(line, "x must increase strictly (" + fmt_num(v[0]) + " after " + fmt_num(xs->back()) + ")");
    xs->push_back(v[0]);
    ys->push_back(v[1]);
  }
  if (xs->size() < 2) bad(0, "needs at least 2 rows x,y (got " + std::to_string(xs->size()) + ")");
  return {xs, ys, io::fnv1a64_hex(bytes)};
}

/// The seeded rough ground: a Gaussian random height with RMS h and correlation
/// exp(-r^2 / (2 l^2)) by the random-phase method (K modes y = h sqrt(2/K) sum cos(k_j x + phi_j),
/// k_j ~ Normal(0, 1/l^2), phi_j uniform), tabulated every l/16 on [-extent, extent].
std::pair<Table, Table> make_rough(const RunConfig& c) {
  constexpr int K = 64;
  const double h = c.rough_rms, l = c.rough_length, ext = c.rough_extent;
  std::vector<double> k(K), phase(K);
  for (int j = 0; j < K; ++j) {
    k[std::size_t(j)] = random::normal(c.rough_seed, 0, random::rough_ground, std::uint64_t(j)) / l;
    phase[std::size_t(j)] =
        2 * std::numbers::pi * random::uniform(c.rough_seed, 1, random::rough_ground, std::uint64_t(j));
  }
  const double dx = l / 16;
  const auto n = std::size_t(std::ceil(2 * ext / dx)) + 1;
  auto xs = std::make_shared<std::vector<double>>(n), ys = std::make_shared<std::vector<double>>(n);
  const double amp = h * std::sqrt(2.0 / K);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = -ext + double(i) * dx;
    double y = 0;
    for (int j = 0; j < K; ++j) y += std::cos(k[std::size_t(j)] * x + phase[std::size_t(j)]);
    (*xs)[i] = x;
    (*ys)[i] = amp * y;
  }
  return {xs, ys};
}

/// The rough ground's table (profile grounds are read once into RunConfig::profile).
std::pair<Table, Table> rough_table(const RunConfig& c) {
  const std::string key = "rough:" + fmt_num(c.rough_rms) + ":" + fmt_num(c.rough_length) + ":" +
                          fmt_num(c.rough_extent) + ":" + std::to_string(c.rough_seed);
  return cached(key, [&] { return make_rough(c); });
}

}  // namespace

Terrain make_terrain(const RunConfig& c) {
  switch (c.terrain) {
    case TerrainKind::profile: {
      if (!c.profile.x)
        throw std::logic_error("make_terrain: a profile ground that resolve_run did not read");
      return ProfileTerrain{c.profile.x, c.profile.y};
    }
    case TerrainKind::rough: {
      const auto t = rough_table(c);
      return ProfileTerrain{t.first, t.second};
    }
    case TerrainKind::flat:
      return FlatTerrain{};
    case TerrainKind::wavy:
      return WavyTerrain{c.wave_amplitude, c.wave_length};
    case TerrainKind::stairs:
      return StairsTerrain{c.stair_width, c.stair_height, 2 * c.model.l_max};
  }
  return FlatTerrain{};
}

StepConfig step_config(const RunConfig& c, const analysis::Rule& rule) {
  StepConfig s;
  s.locate = c.events == EventsMode::located;
  s.max_events = c.max_events;
  s.beta_max = rule.beta_max;
  s.scheme = c.scheme;
  s.kinks = c.kinks == KinksMode::located;
  s.restart = c.after_event == AfterEvent::restart;
  return s;
}

RunConfig resolve_run(const toml::table& table, std::string_view where, const RunConfig* same_ground) {
  Reader r(table, where);
  r.reject_unknown(keys::of("model"));
  RunConfig c;
  Model& m = c.model;
  // every key of the lists, each checked against its own range
#define PODIA_READ_MODEL(key, type, def, check, ...) r.read(#key, check, m.key);
  PODIA_MODEL_KEYS(PODIA_READ_MODEL)
#undef PODIA_READ_MODEL
#define PODIA_READ_RUN(key, type, def, check, ...) r.read(#key, check, c.key);
  PODIA_RUN_KEYS(PODIA_READ_RUN)
#undef PODIA_READ_RUN

  // defaults that follow from other keys
  if (!r.has("body_length")) m.body_length = m.feet * m.spacing;
  if (!r.has("beta0") && c.terrain == TerrainKind::stairs)
    c.beta0 = std::atan(c.stair_height / c.stair_width);
  if (!r.has("switch_band") && c.switch_rule == SwitchRule::step) m.switch_band = 0;
  if (!r.has("sample_dt")) c.sample_dt = std::max(c.sample_dt, c.dt);
  if (c.fmax_share > 0) {  // Table 1: the force per foot is weight / (share N)
    c.fmax.assign(1, m.mg / (c.fmax_share * m.feet));
  }
  if (c.fmax.size() == 1) c.fmax.assign(std::size_t(m.feet), c.fmax.front());

  // what one key's range cannot say
  require(m.l_min < m.l_max, where, "l_min",
          "must be < l_max (got " + fmt_num(m.l_min) + " >= " + fmt_num(m.l_max) + ")");
  require(m.l_c > m.l_min && m.l_c < m.l_max, where, "l_c", "must lie strictly between l_min and l_max");
  require(int(c.fmax.size()) == m.feet, where, "fmax",
          "needs 1 or " + std::to_string(m.feet) + " values (got " + std::to_string(c.fmax.size()) + ")");
  if (c.theta0)
    require(int(c.theta0->size()) == m.feet, where, "theta0",
            "needs " + std::to_string(m.feet) + " values (got " + std::to_string(c.theta0->size()) + ")");
  const double mu = m.mu(), I = m.inertia();
  require(std::isfinite(mu) && std::isfinite(1 / mu), where, "gamma",
          "makes the mass mu = mg / gamma = " + fmt_num(mu) + ", which is not a usable number");
  require(std::isfinite(I) && (I == 0 || std::isfinite(1 / I)), where, "body_length",
          "makes the inertia I = 0.04 mu D^2 = " + fmt_num(I) + ", which is not a usable number");
  require(c.dt <= c.t_end, where, "dt", "must be <= t_end");
  require(m.switch_band == 0 || c.switch_rule == SwitchRule::hysteresis, where, "switch_band",
          "needs switch_rule = \"hysteresis\" (the step rule switches on the sign: band 0)");
  if (c.terrain == TerrainKind::rough) {
    const double points = 2 * c.rough_extent / (c.rough_length / 16);
    require(points <= 1e7, where, "rough_extent",
            "makes a table of " + fmt_num(points) + " points (extent / length must be <= 3e5)");
  }
  if (c.terrain == TerrainKind::profile)  // read here, once: every run stands on these bytes
    c.profile = same_ground && same_ground->terrain == TerrainKind::profile &&
                        same_ground->profile_file == c.profile_file && same_ground->profile.x
                    ? same_ground->profile
                    : read_profile(c.profile_file, where);
  if (c.terrain == TerrainKind::rough) rough_table(c);  // checked here
  // t_end and sample_dt need not be multiples of dt: the last step ends at t_end and samples
  // come from the steps' dense output (ensemble/driver.hpp)
  run_steps(c.t_end, c.dt, std::string(where) + "t_end");
  if (!(c.t_end / c.sample_dt <= max_run_steps))
    fail(where, "sample_dt",
         fmt_num(c.sample_dt) + " makes " + fmt_num(c.t_end / c.sample_dt) + " samples to t_end = " +
             fmt_num(c.t_end) + ", more than a run may take (" + fmt_num(max_run_steps) + ")");
  // A refused run is refused here, before anything is written.
  stiffness_refinement(c);
  return c;
}

analysis::Windows resolve_windows(const toml::table* table, double t_end, double sample_dt, int feet) {
  analysis::Windows w;
  if (feet > 10) w.order_eps = std::numbers::pi / 50 * (10.0 / feet);
  w.metric_from = 0.8 * t_end;
  w.metric_to = t_end;
  w.spectrum_from = w.stroke_from = 0.5 * t_end;
  w.spectrum_to = w.stroke_to = t_end;
  w.sample_dt = sample_dt;
  if (table) {
    Reader r(*table, "measure.");
    r.reject_unknown(keys::of("measure"));
#define PODIA_READ_WINDOW(key, type, def, check, ...) r.read(#key, check, w.key);
    PODIA_WINDOW_KEYS(PODIA_READ_WINDOW)
#undef PODIA_READ_WINDOW
  }
  auto window = [&](const char* name, double from, double to) {
    if (!(from >= 0 && from < to && to <= t_end + 1e-9))
      fail("measure.", name,
           "window [" + fmt_num(from) + ", " + fmt_num(to) +
               "] must lie inside [0, t_end = " + fmt_num(t_end) + "]");
  };
  window("metric_from", w.metric_from, w.metric_to);
  window("spectrum_from", w.spectrum_from, w.spectrum_to);
  window("stroke_from", w.stroke_from, w.stroke_to);
  return w;
}

analysis::Rule resolve_rule(const toml::table* table) {
  analysis::Rule rule;
  if (table) {
    Reader r(*table, "rule.");
    r.reject_unknown(keys::of("rule"));
#define PODIA_READ_RULE(key, type, def, check, ...) r.read(#key, check, rule.key);
    PODIA_RULE_KEYS(PODIA_READ_RULE)
#undef PODIA_READ_RULE
  }
  return rule;
}

SimulateConfig resolve_simulate(const toml::table& doc) {
  toml::table model = doc;
  const toml::node* measure = doc.get("measure");
  const toml::node* rule = doc.get("rule");
  if (measure && !measure->is_table()) fail("", "measure", "must be a table");
  if (rule && !rule->is_table()) fail("", "rule", "must be a table");
  model.erase("measure");
  model.erase("rule");
  SimulateConfig s;
  s.run = resolve_run(model);
  s.windows = resolve_windows(measure ? measure->as_table() : nullptr, s.run.t_end, s.run.sample_dt,
                              s.run.model.feet);
  s.rule = resolve_rule(rule ? rule->as_table() : nullptr);
  return s;
}

nlohmann::json to_json(const RunConfig& c) {
  const Model& m = c.model;
  nlohmann::json j;
#define PODIA_JSON_MODEL(key, type, def, check, ...) j[#key] = json_of(m.key, check);
  PODIA_MODEL_KEYS(PODIA_JSON_MODEL)
#undef PODIA_JSON_MODEL
#define PODIA_JSON_RUN(key, type, def, check, ...) json_into(j, #key, c.key, check);
  PODIA_RUN_KEYS(PODIA_JSON_RUN)
#undef PODIA_JSON_RUN
  return j;
}

}  // namespace podia
