// A RunReduction becomes analysis::RunTotals, finished by analysis::finish_run (the CPU rule).
#include "cuda/finish.hpp"

#include <cmath>
#include <limits>

#include "cuda/reducer.hpp"

namespace podia::cuda {

ReduceConfig reduce_config(const analysis::Windows& w, const analysis::Rule& rule) {
  ReduceConfig c;
  c.metric_from = w.metric_from;
  c.metric_to = w.metric_to;
  c.spectrum_from = w.spectrum_from;
  c.spectrum_to = w.spectrum_to;
  c.stroke_from = w.stroke_from;
  c.stroke_to = w.stroke_to;
  c.order_eps = w.order_eps;
  c.beta_max = rule.beta_max;
  // At most floor((to - from + 2 tol) / sample_dt) + 1 samples fall inside the window.
  c.spectrum_cap = int((w.spectrum_to - w.spectrum_from) / w.sample_dt + 3);
  return c;
}

analysis::RunMeasures finish(const RunReduction& r, std::span<const double> spectrum_y, double direction,
                             const analysis::Windows& w, const analysis::Rule& rule) {
  const analysis::Failure kf = kernel_failure(r.fail);
  const double failure_time =
      kf == analysis::Failure::none ? std::numeric_limits<double>::quiet_NaN() : r.fail_time;
  const analysis::RunTotals t{.last_t = r.last_t,
                              .max_abs_beta = r.max_abs_beta,
                              .min_clearance = r.min_clearance,
                              .nonfinite_time = r.nonfinite_time,
                              .touch_time = r.touch_time,
                              .tilt_time = r.tilt_time,
                              .steps = r.steps,
                              .metric_n = r.metric_n,
                              .m_t0 = r.m_t0,
                              .m_x0 = r.m_x0,
                              .m_W0 = r.m_W0,
                              .m_t1 = r.m_t1,
                              .m_x1 = r.m_x1,
                              .m_W1 = r.m_W1,
                              .y_sum = r.y_sum,
                              .p_sum = r.p_sum,
                              .p_n = r.p_n,
                              .spec_n = r.spec_n,
                              .spec_t0 = r.spec_t0,
                              .spec_t1 = r.spec_t1,
                              .spectrum_y = spectrum_y,
                              .strokes = r.strokes,
                              .stroke_sum = r.stroke_sum};
  return analysis::finish_run(t, direction, w, rule, kf, failure_time);
}

}  // namespace podia::cuda
