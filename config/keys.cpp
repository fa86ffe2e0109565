// The parameter table: the lists of kernels/model_keys.hpp, config/run_config.hpp,
// analysis/rule.hpp and config/sweep_keys.hpp expanded into rows.
#include "config/keys.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "config/boundary_keys.hpp"
#include "config/run_config.hpp"
#include "config/sweep_keys.hpp"

namespace podia::keys {
namespace {

std::string_view type_name(double) { return "number"; }
std::string_view type_name(int) { return "whole number"; }
std::string_view type_name(std::uint64_t) { return "whole number"; }
std::string_view type_name(const PerFoot&) { return "number or list"; }
std::string_view type_name(const FootAngles&) { return "list"; }
std::string_view type_name(const std::string&) { return "path"; }
template <class E>
requires std::is_enum_v<E> std::string_view type_name(E) { return "word"; }

std::string shown(double v, const Check&) { return number_text(v); }
std::string shown(int v, const Check&) { return std::to_string(v); }
std::string shown(std::uint64_t v, const Check&) { return std::to_string(v); }
std::string shown(const std::vector<double>& v, const Check&) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + number_text(x);
  return s;
}
std::string shown(const FootAngles&, const Check&) { return ""; }
std::string shown(const std::string& v, const Check&) { return v; }
template <class E>
requires std::is_enum_v<E> std::string shown(E v, const Check& c) {
  return std::string(c.choice_name(int(v)));
}

template <class T>
Key row(std::string_view table, std::string_view name, const T& def, const Check& check, Sweep sweep,
        std::string_view unit, std::string_view show, std::string_view meaning) {
  return Key{
      table,  name, type_name(def), check, sweep, unit, show.empty() ? shown(def, check) : std::string(show),
      meaning};
}

std::vector<Key> build() {
  std::vector<Key> t;
  using enum Sweep;
#define PODIA_ROW(table, key, type, def, check, sweep, unit, show, meaning) \
  {                                                                         \
    const type d_ = def;                                                    \
    t.push_back(row(table, #key, d_, check, sweep, unit, show, meaning));   \
  }
#define PODIA_MODEL_ROW(key, type, def, check, sweep, unit, show, meaning) \
  PODIA_ROW("model", key, type, def, check, sweep, unit, show, meaning)
#define PODIA_MEASURE_ROW(key, type, def, check, sweep, unit, show, meaning) \
  PODIA_ROW("measure", key, type, def, check, sweep, unit, show, meaning)
#define PODIA_RULE_ROW(key, type, def, check, sweep, unit, show, meaning) \
  PODIA_ROW("rule", key, type, def, check, sweep, unit, show, meaning)
#define PODIA_SWEEP_ROW(key, type, def, check, sweep, unit, show, meaning) \
  PODIA_ROW("sweep", key, type, def, check, sweep, unit, show, meaning)
#define PODIA_PERTURB_ROW(key, type, def, check, sweep, unit, show, meaning) \
  PODIA_ROW("perturb", key, type, def, check, sweep, unit, show, meaning)
#define PODIA_BOUNDARY_ROW(key, type, def, check, sweep, unit, show, meaning) \
  PODIA_ROW("boundary", key, type, def, check, sweep, unit, show, meaning)
  PODIA_MODEL_KEYS(PODIA_MODEL_ROW)
  PODIA_RUN_KEYS(PODIA_MODEL_ROW)
  PODIA_WINDOW_KEYS(PODIA_MEASURE_ROW)
  PODIA_RULE_KEYS(PODIA_RULE_ROW)
  PODIA_SWEEP_KEYS(PODIA_SWEEP_ROW)
  PODIA_PERTURB_KEYS(PODIA_PERTURB_ROW)
  PODIA_BOUNDARY_KEYS(PODIA_BOUNDARY_ROW)
#undef PODIA_ROW
#undef PODIA_MODEL_ROW
#undef PODIA_MEASURE_ROW
#undef PODIA_RULE_ROW
#undef PODIA_SWEEP_ROW
#undef PODIA_PERTURB_ROW
#undef PODIA_BOUNDARY_ROW
  return t;
}

}  // namespace

std::string range_text(const Key& k) {
  if (k.type == "path") return "a file";
  if (k.type == "word") {
    std::string s;
    for (int i = 0; !k.check.choice_name(i).empty(); ++i)
      s += (i ? " | " : "") + std::string(k.check.choice_name(i));
    return s;
  }
  return k.check.describe();
}

std::string number_text(double v) {
  // pi and its simple fractions as such (pi/6, not 0.523598775598)
  for (int den : {1, 2, 3, 4, 6, 12, 50}) {
    const std::string name = den == 1 ? "pi" : "pi/" + std::to_string(den);
    if (v == std::numbers::pi / den) return name;
    if (v == -std::numbers::pi / den) return "-" + name;
  }
  if (v == std::floor(v) && std::abs(v) < 1e16) return std::to_string(std::int64_t(v));
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string Check::describe() const {
  if (pm1) return "1 or -1";
  if (!choices.empty()) {
    std::vector<std::string_view> w;
    for (int i = 0; !choice_name(i).empty(); ++i) w.push_back(choice_name(i));
    std::string s;
    for (std::size_t i = 0; i < w.size(); ++i)
      s += (i == 0 ? "" : i + 1 == w.size() ? " or " : ", ") + std::string(w[i]);
    return s;
  }
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string(lo_open ? "> " : ">= ") + number_text(lo) + (hi_open ? " and < " : " and <= ") +
           number_text(hi);
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + number_text(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + number_text(hi);
  return "finite";
}

int Check::choice_index(std::string_view word) const {
  for (int i = 0;; ++i) {
    const std::string_view c = choice_name(i);
    if (c.empty()) return -1;
    if (c == word) return i;
  }
}

std::string_view Check::choice_name(int i) const {
  std::string_view rest = choices;
  for (int k = 0; !rest.empty(); ++k) {
    const auto bar = rest.find('|');
    const std::string_view w = rest.substr(0, bar);
    if (k == i) return w;
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  return {};
}

void require_value(std::string_view dotted, const Check& check, double v) {
  if (!std::isfinite(v))
    throw ConfigError("key '" + std::string(dotted) + "': must be a finite number (got " + number_text(v) +
                      ")");
  if (!check.admits(v))
    throw ConfigError("key '" + std::string(dotted) + "': must be " + check.describe() + " (got " +
                      number_text(v) + ")");
}

const std::vector<Key>& table() {
  static const std::vector<Key> t = build();
  return t;
}

const Key* find(std::string_view tab, std::string_view name) {
  for (const Key& k : table())
    if (k.table == tab && k.name == name) return &k;
  return nullptr;
}

std::vector<const Key*> of(std::string_view tab) {
  std::vector<const Key*> v;
  for (const Key& k : table())
    if (k.table == tab) v.push_back(&k);
  return v;
}

std::vector<std::string_view> names_of(std::string_view tab) {
  std::vector<std::string_view> v;
  for (const Key* k : of(tab)) v.push_back(k->name);
  return v;
}

std::string format_text() {
  std::size_t w_key = 3, w_type = 4, w_def = 7, w_range = 5, w_unit = 4;
  for (const Key& k : table()) {
    w_key = std::max(w_key, k.dotted().size());
    w_type = std::max(w_type, k.type.size());
    w_def = std::max(w_def, k.defaults.size());
    w_range = std::max(w_range, range_text(k).size());
    w_unit = std::max(w_unit, k.unit.size());
  }
  auto pad = [](std::string s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  std::string out = pad("key", w_key) + "  " + pad("type", w_type) + "  " + pad("default", w_def) + "  " +
                    pad("range", w_range) + "  " + pad("unit", w_unit) + "  sweep          meaning\n";
  for (const Key& k : table())
    out += pad(k.dotted(), w_key) + "  " + pad(std::string(k.type), w_type) + "  " + pad(k.defaults, w_def) +
           "  " + pad(range_text(k), w_range) + "  " + pad(std::string(k.unit), w_unit) + "  " +
           pad(std::string(to_string(k.sweep)), 13) + "  " + std::string(k.meaning) + "\n";
  out +=
      "\nAny key whose sweep column says yes can be a grid axis: [sweep] KEY = {from = a, to = b, steps = "
      "n}\n"
      "or a list (a [measure] or [rule] key as \"measure.KEY\" or \"rule.KEY\").\n";
  return out;
}

std::string format_markdown() {
  std::string out = "| key | meaning | default | range | unit | sweep |\n|---|---|---|---|---|---|\n";
  for (const Key& k : table()) {
    std::string range = range_text(k);
    std::string meaning(k.meaning);
    for (std::string* s : {&range, &meaning}) {  // a bar inside a cell would end it
      for (std::size_t p = 0; (p = s->find('|', p)) != std::string::npos; p += 2) s->replace(p, 1, "\\|");
    }
    out += "| `" + k.dotted() + "` | " + meaning + " | " + k.defaults + " | " + range + " | " +
           std::string(k.unit) + " | " + std::string(to_string(k.sweep)) + " |\n";
  }
  return out;
}

std::string did_you_mean(std::string_view got, const std::vector<std::string_view>& known) {
  // Levenshtein distance, one row at a time
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string_view best;
  std::size_t best_d = 3;
  for (const std::string_view k : known) {
    const std::size_t d = distance(got, k);
    if (d < best_d && 2 * d < got.size()) {
      best = k;
      best_d = d;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + std::string(best) + "'?)";
}

}  // namespace podia::keys
