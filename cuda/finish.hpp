#pragma once
/// The host half of the GPU reducer: a run's RunReduction (and its spectrum-window y samples)
/// becomes analysis::RunMeasures by the rule of analysis::RunAccumulator::finish: earliest
/// failure (the integrator's wins ties), window coverage, the stall clause (c), the gait rule.
#include <span>

#include "analysis/rule.hpp"
#include "analysis/run_measures.hpp"
#include "cuda/job.hpp"
#include "ensemble/engine.hpp"

namespace podia::cuda {

/// The reducer's windows and thresholds from the analysis ones (spectrum_cap: room to allocate).
ReduceConfig reduce_config(const analysis::Windows& w, const analysis::Rule& rule);

/// The integrator's FailBits as a failure clause: the CPU engine's mapping.
using podia::kernel_failure;

/// analysis::finish_run (the rule RunAccumulator::finish applies) on a device reduction. `spectrum_y`: the run's y samples in the
/// spectrum window, r.spec_n of them (fewer only if the capacity ran out).
analysis::RunMeasures finish(const RunReduction& r, std::span<const double> spectrum_y, double direction,
                             const analysis::Windows& w, const analysis::Rule& rule);

}  // namespace podia::cuda
