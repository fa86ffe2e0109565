#pragma once
/// The keys of a boundary document's [boundary] table, declared once (columns as in
/// kernels/model_keys.hpp): config/keys.cpp expands them into the parameter table,
/// config/boundary_config.cpp reads them. The rest of the document is a sweep's: [sweep]
/// names the axes, the last one the inner axis (searched along) and the first, if there are
/// two, the outer one (one boundary search per value); the inner axis's `steps` is the coarse scan.
#include <cstdint>
#include <string>

namespace podia {

/// What crosses the level: the stability limits and the crawl/bounce transition, or the mean
/// of one run measure (the names of analysis/run_measures.hpp's fields).
enum class BoundaryMeasure {
  limits,
  mean_p,
  mean_speed,
  mean_height,
  x_displacement,
  y_std,
  band_amplitude,
  frequency,
  cost_of_locomotion,
  cost_of_transport,
  mean_stroke
};

#define PODIA_BOUNDARY_KEYS(X)                                                                            \
  X(measure, BoundaryMeasure, BoundaryMeasure::limits,                                                    \
    choice("limits|mean_p|mean_speed|mean_height|x_displacement|y_std|band_amplitude|frequency|"          \
           "cost_of_locomotion|cost_of_transport|mean_stroke"),                                           \
    fixed, "-", "",                                                                                       \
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
