// Order parameter: p = min(1, 2 / N_c), N_c = 1 + #{sorted gaps > eps} (MODEL.md §4).
#include "analysis/order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace podia::analysis {

double order_parameter(std::span<const double> theta, std::vector<double>& scratch, double eps) {
  scratch.clear();
  for (double t : theta) {
    if (!std::isnan(t)) scratch.push_back(t);
  }
  if (scratch.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(scratch.begin(), scratch.end());
  int clusters = 1;
  for (std::size_t i = 1; i < scratch.size(); ++i) {
    if (scratch[i] - scratch[i - 1] > eps) ++clusters;  // a gap equal to eps stays in the cluster
  }
  return std::min(1.0, 2.0 / clusters);
}

double order_parameter(std::span<const double> theta, double eps) {
  std::vector<double> scratch;
  scratch.reserve(theta.size());
  return order_parameter(theta, scratch, eps);
}

}  // namespace podia::analysis
