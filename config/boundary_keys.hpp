#pragma once
/// The keys of a boundary document's [boundary] table, declared once (columns as in
/// kernels/model_keys.hpp): config/keys.cpp expands them into the parameter table,
/// config/boundary_config.cpp reads them. The rest of the document is a sweep's: [sweep]
/// names the axes, the last one the inner axis (searched along) and the first, if there are
/// two, the outer one (one boundary search per value); the inner axis's `steps` is the coarse scan.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "analysis/run_measures.hpp"

namespace podia {

namespace boundary_detail {
template <class T>
inline constexpr bool is_number = std::is_same_v<T, double> || std::is_same_v<T, int>;
template <class T>
constexpr double as_number(const T& v) {
  if constexpr (is_number<T>)
    return double(v);
  else
    return analysis::RunMeasures::nan;
}
}  // namespace boundary_detail

/// The run measures a boundary search can follow: every field of PODIA_RUN_MEASURES that is a
/// number (double or int; not the failure clause or the gait, which `limits` follows), in the
/// list's order. A measure added to that list can be searched at once.
inline constexpr std::size_t searchable_measure_count = 0
#define PODIA_X(type, name, init, meaning) +std::size_t(boundary_detail::is_number<type>)
    PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
    ;
inline constexpr std::array<std::string_view, searchable_measure_count> searchable_measures = [] {
  std::array<std::string_view, searchable_measure_count> names{};
  std::size_t i = 0;
#define PODIA_X(type, name, init, meaning) \
  if (boundary_detail::is_number<type>) names[i++] = #name;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return names;
}();

/// What crosses the level: `limits` (the stability limits and the crawl/bounce transition), or
/// the mean of a searchable measure: the value i + 1 for `searchable_measures[i]`.
enum class BoundaryMeasure : int { limits = 0 };

/// The measure `which` of one run (NaN for `limits`).
inline double measure_value(const analysis::RunMeasures& m, BoundaryMeasure which) {
  [[maybe_unused]] int k = 1;
  const int want = int(which);
#define PODIA_X(type, name, init, meaning) \
  if (boundary_detail::is_number<type> && k++ == want) return boundary_detail::as_number(m.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  return analysis::RunMeasures::nan;
}

/// The `measure` key's words, "limits|NAME|...": the searchable measures.
inline constexpr auto boundary_measure_chars = [] {
  constexpr std::size_t size = [] {
    std::size_t s = std::string_view("limits").size();
    for (std::string_view n : searchable_measures) s += 1 + n.size();
    return s;
  }();
  std::array<char, size + 1> w{};
  std::size_t at = 0;
  for (char ch : std::string_view("limits")) w[at++] = ch;
  for (std::string_view n : searchable_measures) {
    w[at++] = '|';
    for (char ch : n) w[at++] = ch;
  }
  return w;
}();
inline constexpr std::string_view boundary_measure_words{boundary_measure_chars.data(),
                                                         boundary_measure_chars.size() - 1};

#define PODIA_BOUNDARY_KEYS(X)                                                                            \
  X(measure, BoundaryMeasure, BoundaryMeasure::limits, choice(boundary_measure_words), fixed, "-", "",    \
    "what crosses the level: limits (the failure fraction: lower and upper stability limits; the bounce " \
    "fraction among stable runs: the transition) or a run measure's mean over a probe")                   \
  X(level, double, 0.5, finite(), fixed, "-", "",                                                         \
    "the level the statistic crosses (for limits, a fraction: in [0, 1])")                                \
  X(resolution, double, 0.01, gt(0), fixed, "inner axis", "",                                             \
    "bisection ends when a bracket is this narrow on the inner axis (the inner axis's grid step)")        \
  X(max_starts, int, 0, between(0, 1000000), fixed, "-", "0 (off)",                                       \
    "more starts near a crossing: the probes that hold a crossing's interval open double their starts, "  \
    "up to this many, while it is wider than 2 resolutions (0: the sweep's initial_states only)")

}  // namespace podia
