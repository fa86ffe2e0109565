#pragma once
/// The parameter table: every key of the run model, the measure windows, the failure rule and
/// the sweep, declared once in a list (kernels/model_keys.hpp, config/run_config.hpp,
/// analysis/rule.hpp, config/sweep_config.hpp) and expanded here into rows that reading,
/// checking, JSON, sweep axes and `podia keys` all use.
///
/// A row's `check` is written with the helpers below: `gt(0)` (> 0), `ge(0)` (>= 0),
/// `open(a, b)`, `closed(a, b)`, `between(a, b)` (whole numbers, inclusive), `sign()` (1 or -1),
/// `choice("a|b|c")` (a word), `finite()`. Every number must be finite unless its check says so.
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace podia {

/// A bad input: one line that names the field.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace keys {

/// The values a key allows.
struct Check {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;
  bool pm1 = false;               ///< exactly 1 or -1
  std::string_view choices = {};  ///< a word out of "a|b|c"

  /// Whether a finite number v is allowed.
  constexpr bool admits(double v) const {
    if (pm1) return v == 1.0 || v == -1.0;
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "> 0", ">= 0 and <= 1", "1 or -1", "flat, wavy or stairs", ...
  std::string describe() const;
  /// The index of `word` among the choices, or -1.
  int choice_index(std::string_view word) const;
  /// The i-th choice.
  std::string_view choice_name(int i) const;
};

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr Check finite() { return {}; }
constexpr Check gt(double a) { return {a, inf, true, true}; }
constexpr Check ge(double a) { return {a, inf, false, true}; }
constexpr Check open(double a, double b) { return {a, b, true, true}; }
constexpr Check closed(double a, double b) { return {a, b, false, false}; }
constexpr Check between(double a, double b) { return {a, b, false, false}; }
constexpr Check sign() { return {-1, 1, false, false, true}; }
constexpr Check choice(std::string_view words) { return {-inf, inf, true, true, false, words}; }

/// How a key may vary inside one sweep.
enum class Sweep {
  lane,   ///< per run: the lanes of one batch may differ
  group,  ///< per group of runs: runs with equal values are integrated together
  fixed,  ///< one value for the whole sweep (a list, a word, or the foot count)
};
/// The sweep column's words, as `podia keys` prints them.
constexpr std::string_view to_string(Sweep s) {
  return s == Sweep::lane ? "yes" : s == Sweep::group ? "yes (grouped)" : "no";
}

/// One key of the table.
struct Key {
  std::string_view table;  ///< "model", "measure", "rule", "sweep", "perturb" or "boundary"
  std::string_view name;   ///< as written in TOML and --set (inside its table)
  std::string_view type;   ///< "number", "whole number", "word", "list", "number or list"
  Check check;
  Sweep sweep;
  std::string_view unit;
  std::string defaults;  ///< the default as printed
  std::string_view meaning;
  /// "model.mg", ...
  std::string dotted() const { return std::string(table) + "." + std::string(name); }
};

/// Every key, table by table: model, measure, rule, sweep, perturb, boundary.
const std::vector<Key>& table();
/// The row of `table.name`, or nothing.
const Key* find(std::string_view table, std::string_view name);
/// The keys of one table.
std::vector<const Key*> of(std::string_view table);
/// Their names (for `did_you_mean`).
std::vector<std::string_view> names_of(std::string_view table);

/// The range column of a key: its check in words, its choices ("a | b"), or "a file".
std::string range_text(const Key& k);
/// The table as aligned text (`podia keys`) or as a Markdown table (docs/keys.md's).
std::string format_text();
std::string format_markdown();

/// A number as the tables print it (12 significant digits).
std::string number_text(double v);

/// Checks a finite-number requirement and `check` for key `dotted`; throws a ConfigError
/// naming the key, the value and the range it broke.
void require_value(std::string_view dotted, const Check& check, double v);

/// " (did you mean 'NAME'?)" with the name of `known` nearest to `got` by edit distance, when it
/// is near (at most 2 edits, and fewer than half of got's letters); "" when none is. For the
/// errors that name an unknown key, preset or command.
std::string did_you_mean(std::string_view got, const std::vector<std::string_view>& known);

}  // namespace keys
}  // namespace podia
