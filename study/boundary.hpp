#pragma once
/// The probe scheduler of `podia boundary`: for every value of the outer axis (a column), where
/// along the inner axis a probe's statistic crosses a level.
///
/// A probe is a cell of K starts at one (outer, inner) point. Probes lie on a fine grid of the
/// inner axis, from + (to - from) i / (n - 1) with n = round((to - from) / resolution) + 1, the
/// values of a sweep with `steps = n`: probe (column c, index i) is cell c n + i of that grid
/// sweep, its runs c n K + i K + k (k = 0..K-1, state k the sweep's draw k). So a probe equals the
/// grid sweep's cell bit for bit, and nothing depends on threads, chunks or rounds.
///
/// Method, every column at once (every round, all the columns' new probes in one engine call):
///   round 0   the coarse scan: the document's inner axis (`steps` values), snapped to the grid;
///   brackets  each pair of neighbouring scan probes whose statistics lie on either side of the
///             level (side = value >= level) is a bracket; there may be several a column;
///   round r   every open bracket (b - a > 1 grid steps) probes its midpoint and keeps the half
///             whose ends differ in side, until b - a = 1 (the resolution). All the round's new
///             probes, of all columns, go to the engine in one call, so lanes and threads stay full.
///   seeding   the scan is made only in the anchor columns (every S-th, S = 8 for 17 columns or
///             more, and the last). Every other column c is seeded from its two parents c -+ s
///             (s the lowest set bit of c; the right one clipped to the last column), which are
///             anchors or columns of a coarser level, as soon as both are complete: for each of
///             their crossings (the same kinds and number of each, all resolved) a bracket of the
///             parents' estimates interpolated to c, -+ 2 grid steps, probed at both ends in one
///             round. A seed with both ends on one side of the level moves that way (a bracket as
///             wide again beyond the end it probed; up to 3 times). Seeds that hold are bisected;
///             a column with one that cannot (a range end, an end the wrong way or undefined), or
///             whose parents' crossings differ, is scanned after all. A statistic crossing in
///             neither parent is taken to cross nowhere in between: a seeded column can miss a
///             crossing that neither parent has (a narrow band);
///   estimate  the level's linear interpolation between the final bracket's two probes;
///   starts    with `max_starts` M > K, once every column is done: while a crossing's interval
///             is wider than 2 resolutions, the probes that hold it open (its final bracket's
///             ends and the probes its interval reaches over) double their starts, up to M, in
///             rounds of all such probes. A crossing whose bracket's ends then agree in side
///             takes the column's probed pair nearest its estimate that differs, and is
///             bisected again (a new probe takes as many starts as the bracket's ends);
///   interval  estimate -+ 1.96 s / |slope|: s the statistic's spread at the level (binomial
///             sqrt(L (1 - L) / K) for a fraction, over the runs it counts; the standard error
///             of the mean for a measure), the slope a least-squares line (Eigen) through the
///             column's probes within 4 grid steps (or a quarter of the scan bracket) of the final
///             bracket; never narrower than the bracket. It also holds every probe of the
///             column next to the bracket whose statistic does not differ from the level
///             (|value - L| <= 1.96 spread, its own spread: a flat stretch, a few stable runs) up
///             to the first that does or is undefined, and reaches no further than the scan
///             bracket widened over those (a differing probe inside the scan bracket bounds it).
/// Statistics (measure = "limits"): the failure fraction (falling through the level: "lower",
/// rising: "upper") and the bounce fraction among stable runs (rising: "transition", falling:
/// "transition_back"; undefined where no run is stable, and a bracket that meets such a probe
/// ends unresolved). Otherwise the mean of one run measure over its finite values ("rise",
/// "fall"). A column without a crossing of a statistic is reported as such ("no_limit",
/// "no_transition", "no_crossing"), never invented.
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "analysis/cells.hpp"
#include "analysis/run_measures.hpp"
#include "config/boundary_config.hpp"
#include "ensemble/sweep.hpp"

namespace podia {

/// A boundary search, resolved and checked.
struct BoundarySpec {
  SweepSpec grid;  ///< the probes' grid sweep: [outer,] inner refined to the resolution; its
                   ///< `states` is the most starts a probe may take (max_starts, else K)
  BoundarySettings settings;
  int starts = 1;         ///< K: the starts a probe takes first (the document's initial_states)
  std::vector<int> scan;  ///< grid indices of the coarse scan, ascending
  int columns() const { return has_outer() ? int(grid.axes.front().values.size()) : 1; }
  int inner_points() const { return int(grid.axes.back().values.size()); }
  bool has_outer() const { return grid.axes.size() == 2; }
  const Axis& inner() const { return grid.axes.back(); }
  double inner_value(int i) const { return inner().values[std::size_t(i)]; }
  /// The grid sweep's run of start k of probe (column, i): start k is the sweep's draw k, so
  /// the first K of a probe are a K-start grid sweep's cell, bit for bit.
  std::int64_t grid_run(int column, int i, int k) const {
    return (std::int64_t(column) * inner_points() + i) * grid.states + k;
  }
  /// The runs a full grid of K starts a cell at this resolution would take.
  std::int64_t grid_runs() const { return grid.cells() * starts; }
  nlohmann::json to_json() const;
};

/// Resolves and checks a boundary document (sweep tables plus [boundary]); a ConfigError names
/// the key: not one or two axes, a Monte Carlo table, an inner axis that is not a continuous
/// number given as {from, to, steps}, a resolution not below the inner range, a bad [boundary] key.
BoundarySpec parse_boundary(const toml::table& doc, const std::string& base_dir = ".");

/// What a statistic is over one probe's runs.
struct ProbeValue {
  double value;   ///< NaN when undefined (no stable run; no finite measure)
  double spread;  ///< its standard error at the level (see above)
  int n;          ///< runs it counts
};

/// One of the statistics a search follows.
enum class Statistic { fail, bounce, measure };

/// The statistic `stat` over a probe's runs (`measure` names the field for Statistic::measure).
ProbeValue probe_value(Statistic stat, BoundaryMeasure measure, std::span<const analysis::RunMeasures> runs,
                       double level);

/// A crossing found in one column, or a column's "none".
struct Crossing {
  int column = 0;
  std::string kind;  ///< lower, upper, transition, transition_back, rise, fall; or no_*
  double estimate = analysis::RunMeasures::nan, lo = estimate, hi = estimate;  ///< NaN for no_*
  double bracket_lo = estimate, bracket_hi = estimate;  ///< the final bracket's inner values
  int probes = 0;               ///< probes of this bracket (its scan ends and midpoints)
  std::int64_t extra_runs = 0;  ///< starts added to the probes in its interval (max_starts)
  std::string note;             ///< why it is unresolved, if it is
  bool resolved() const { return estimate == estimate; }
};

/// A boundary kind against the outer axis: the first crossing of that kind in each column,
/// with a least-squares line and the standard errors of its slope and intercept.
struct BoundaryFit {
  std::string kind;
  analysis::LimitCurve curve;
  double slope_se, intercept_se;
};

struct BoundaryResult {
  std::vector<Crossing> crossings;                                    ///< column by column, inner ascending
  std::map<std::int64_t, std::vector<analysis::RunMeasures>> probes;  ///< by grid cell
  std::vector<std::int64_t> column_runs;                              ///< runs integrated in each column
  std::vector<int> column_probes;
  int rounds = 0;
  std::int64_t runs = 0;
  std::vector<BoundaryFit> fits;
};

/// Integrates one round's runs (grid runs, in this order) and returns their measures in order.
using RoundRunner =
    std::function<std::vector<analysis::RunMeasures>(const std::vector<std::int64_t>& grid_runs)>;

/// Runs the search (above). Throws ConfigError when no column of any statistic has a crossing
/// after the scan: nothing to bisect, the range or the level is wrong.
BoundaryResult find_boundaries(const BoundarySpec& spec, const RoundRunner& run_round);

/// Line fits of each kind against the outer axis (empty without an outer axis).
std::vector<BoundaryFit> fit_boundaries(const BoundarySpec& spec, const std::vector<Crossing>& crossings);

nlohmann::json to_json(const BoundaryFit& f);

}  // namespace podia
