#pragma once
// Per-cell statistics of a phase diagram and its stability limits (docs/model.md §3-§5).
// A cell holds R runs (initial states) at one parameter point:
//   fail_fraction = #{unstable} / R, crawl_fraction = #{crawl} / R, bounce_fraction = #{bounce} / R
//   p_mean, p_std, speed_mean, speed_std, cost_mean, cot_mean: over the S stable runs
//   (mean = sum / S, std = sqrt(sum (v - mean)^2 / (S - 1)), NaN for S < 2; means NaN for S = 0).
// Limits along axis b for each value a of the other axis (b ascending, cells b_0 < b_1 < ...):
//   stable(j) = fail_fraction(a, b_j) < fail_threshold
//   band      = the stable cells j0..j1 starting at the smallest stable b (j0). On grids of
//               nb >= 20 cells along b, a cell's verdict is a K-run estimate and single cells
//               flip: the band then bridges runs of up to gap = nb / 20 unstable cells, and a
//               stretch shorter than gap + 1 cells is noise, skipped (gap = 0 below 20 cells:
//               strictly contiguous bands)
//   lower     = (b_{j0-1} + b_{j0}) / 2, NaN if j0 = 0   (band touches the axis start)
//   upper     = (b_{j1} + b_{j1+1}) / 2, NaN if j1 is last (band touches the axis end)
//   boundary  = (b_{k-1} + b_k) / 2 for the first band cell k with bounce_fraction >=
//               bounce_threshold (so it equals lower when the band starts bouncing); NaN if
//               no band cell bounces or k = 0
//   each curve fitted by least squares, value = slope * a + intercept, over its finite points.
#include <span>
#include <vector>

#include "analysis/run_measures.hpp"

namespace podia::analysis {

/// Statistics of one phase-diagram cell.
struct CellStats {
  int runs = 0;                  ///< runs in the cell
  double fail_fraction;          ///< share of unstable runs (any failure clause)
  double crawl_fraction;         ///< share of crawls
  double bounce_fraction;        ///< share of bounces
  double p_mean, p_std;          ///< order parameter over stable runs
  double speed_mean, speed_std;  ///< mean speed along e over stable runs
  double cost_mean;              ///< cost of locomotion, mean over stable runs
  double cot_mean;               ///< cost of transport, mean over stable runs
};

/// Aggregate the runs of one cell (definitions above). Non-finite values of a measure are
/// skipped in its mean and std. An empty span gives runs = 0 and every field NaN.
CellStats cell_stats(std::span<const RunMeasures> runs);

/// One limit as a function of the other axis, with its straight-line fit.
struct LimitCurve {
  std::vector<double> along;    ///< axis_a values
  std::vector<double> value;    ///< limit on axis_b at each, NaN where none was seen
  double slope, intercept, r2;  ///< least-squares line over the finite points; NaN if < 2
  int points;                   ///< finite points used in the fit
};

/// The three curves of a phase diagram.
struct Limits {
  LimitCurve lower;     ///< lower stable limit of b
  LimitCurve upper;     ///< upper stable limit of b
  LimitCurve boundary;  ///< crawl-to-bounce boundary inside the lowest stable band
};

/// Lower/upper stability limits and the bounce boundary along axis_b (ascending) for each
/// value of axis_a (definitions above). `cells` is row-major: cells[ia * nb + ib].
/// Throws std::invalid_argument if cells.size() != na * nb or axis_b is not strictly ascending.
Limits stability_limits(std::span<const double> axis_a, std::span<const double> axis_b,
                        std::span<const CellStats> cells, double fail_threshold = 0.5,
                        double bounce_threshold = 0.5);

/// Least-squares line v = slope * a + intercept over the finite (a, v) pairs of `curve`,
/// filling slope, intercept, r2 (1 - SS_res / SS_tot; 1 when the values are all equal) and
/// points. Fewer than 2 finite points, or all at one a, gives NaN slope, intercept and r2.
void fit_line(LimitCurve& curve);

nlohmann::json to_json(const CellStats& c);
void to_json(nlohmann::json& j, const CellStats& c);
nlohmann::json to_json(const LimitCurve& c);
void to_json(nlohmann::json& j, const LimitCurve& c);

}  // namespace podia::analysis
