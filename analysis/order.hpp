#pragma once
// Order parameter (docs/model.md §4):
//   sort the N foot angles theta_n; a new cluster starts wherever the gap to the previous
//   sorted angle exceeds eps (default pi/50); p = 2 / N_c, capped at 1.
// Two anti-phase clusters give p = 1 (a bounce); N spread-out feet give 2 / N (a crawl).
// One code for every backend: the span forms below are the host's way into the PODIA_HD one.
#include <numbers>
#include <span>
#include <vector>

#include "kernels/state.hpp"

namespace podia::analysis {

/// Order parameter p = min(1, 2 / N_c) of the n foot angles `theta` (rad), sorted into `sort`
/// (room for n; it may be theta itself). N_c counts clusters: sorted angles stay in one cluster
/// while each gap is <= eps (a gap exactly equal to eps does not start a new cluster). Angles
/// are not wrapped. NaN angles (detached feet) are ignored; if none is left the result is NaN.
/// Insertion sort: N is small, and nothing is allocated.
PODIA_HD inline double order_parameter(Strided<const double> theta, int n, Strided<double> sort, double eps) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double v = theta[i];
    if (v == v) sort[m++] = v;  // not NaN
  }
  if (m == 0) return ::nan("");
  for (int i = 1; i < m; ++i) {
    const double v = sort[i];
    int j = i - 1;
    while (j >= 0 && sort[j] > v) {
      sort[j + 1] = sort[j];
      --j;
    }
    sort[j + 1] = v;
  }
  int clusters = 1;
  for (int i = 1; i < m; ++i)
    if (sort[i] - sort[i - 1] > eps) ++clusters;  // a gap equal to eps stays in the cluster
  const double p = 2.0 / clusters;
  return p < 1.0 ? p : 1.0;
}

/// The same of the angles `theta`.
double order_parameter(std::span<const double> theta, double eps = std::numbers::pi / 50);

/// Same, sorting into `scratch` (its capacity is reused, so a caller that keeps it
/// allocates nothing after the first call).
double order_parameter(std::span<const double> theta, std::vector<double>& scratch,
                       double eps = std::numbers::pi / 50);

}  // namespace podia::analysis
