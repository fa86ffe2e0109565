// A GPU run's totals finished by analysis::finish_run, with the CPU engine's failure mapping.
#include "cuda/finish.hpp"

#include <cmath>

namespace podia::cuda {

analysis::RunMeasures finish(const analysis::RunTotals& r, std::span<const double> spectrum_y,
                             double fail_bits, double fail_time, double direction, const analysis::Windows& w,
                             const analysis::Rule& rule) {
  const analysis::Failure kf = kernel_failure(fail_bits);
  return analysis::finish_run(r, spectrum_y, direction, w, rule, kf,
                              kf == analysis::Failure::none ? std::nan("") : fail_time);
}

}  // namespace podia::cuda
