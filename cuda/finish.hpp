#pragma once
/// The host half of a GPU run: its totals (the reducer every backend runs,
/// analysis/run_totals.hpp), its spectrum-window y samples and the integrator's failure become
/// analysis::RunMeasures by analysis::finish_run, the CPU engine's rule.
#include <span>

#include "analysis/rule.hpp"
#include "analysis/run_measures.hpp"
#include "ensemble/engine.hpp"

namespace podia::cuda {

/// The run's measures. `spectrum_y`: its y samples in the spectrum window, r.spec_n of them
/// (fewer only if the room ran out); `fail_bits`, `fail_time`: the integrator's FailBits and
/// when (the final Lanes' fail and fail_time).
analysis::RunMeasures finish(const analysis::RunTotals& r, std::span<const double> spectrum_y,
                             double fail_bits, double fail_time, double direction, const analysis::Windows& w,
                             const analysis::Rule& rule);

}  // namespace podia::cuda
