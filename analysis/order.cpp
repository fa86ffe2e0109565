// Order parameter on the host: the PODIA_HD form of order.hpp over a span.
#include "analysis/order.hpp"

namespace podia::analysis {

double order_parameter(std::span<const double> theta, std::vector<double>& scratch, double eps) {
  scratch.resize(theta.size());
  return order_parameter(Strided<const double>{theta.data(), 1}, int(theta.size()),
                         Strided<double>{scratch.data(), 1}, eps);
}

double order_parameter(std::span<const double> theta, double eps) {
  std::vector<double> scratch;
  return order_parameter(theta, scratch, eps);
}

}  // namespace podia::analysis
