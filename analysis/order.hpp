#pragma once
// Order parameter (MODEL.md §4):
//   sort the N foot angles theta_n; a new cluster starts wherever the gap to the previous
//   sorted angle exceeds eps (default pi/50); p = 2 / N_c, capped at 1.
// Two anti-phase clusters give p = 1 (a bounce); N spread-out feet give 2 / N (a crawl).
#include <numbers>
#include <span>
#include <vector>

namespace podia::analysis {

/// Order parameter p = min(1, 2 / N_c) of the foot angles `theta` (rad).
/// N_c counts clusters: sorted angles stay in one cluster while each gap is <= eps
/// (a gap exactly equal to eps does not start a new cluster). Angles are not wrapped.
/// NaN angles (detached feet) are ignored; if none is left the result is NaN.
double order_parameter(std::span<const double> theta, double eps = std::numbers::pi / 50);

/// Same, sorting into `scratch` (its capacity is reused, so a caller that keeps it
/// allocates nothing after the first call).
double order_parameter(std::span<const double> theta, std::vector<double>& scratch,
                       double eps = std::numbers::pi / 50);

}  // namespace podia::analysis
