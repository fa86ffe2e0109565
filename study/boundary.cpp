#include "study/boundary.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

namespace podia {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw ConfigError("key '" + key + "': " + what);
}

/// One bracket of one statistic in one column: grid indices a < b whose probes differ in side.
struct Bracket {
  int column;
  Statistic stat;
  int a, b;     ///< current ends
  int A, B;     ///< the scan bracket it started as
  bool rising;  ///< side(b) (the statistic at b is >= the level)
  int probes = 2;
  std::string dead;             ///< why it stopped unresolved
  int moves = 0;                ///< a seed's moves so far
  std::int64_t extra_runs = 0;  ///< runs added to its probes beyond K (max_starts)
};

/// A seed's half width beyond the interpolated crossing, in grid steps, and how often a seed
/// found on one side of the level moves before its column is scanned instead.
constexpr int seed_margin = 2;
constexpr int seed_moves = 3;

/// The spacing S of the scanned (anchor) columns: the largest power of two up to 8 and below
/// the number of columns (1, every column scanned, for one or two).
int anchor_spacing(int columns) {
  int s = 1;
  while (s < 8 && 2 * s <= columns - 1) s *= 2;
  return s;
}

std::string kind_of(Statistic s, bool rising) {
  switch (s) {
    case Statistic::fail:
      return rising ? "upper" : "lower";
    case Statistic::bounce:
      return rising ? "transition" : "transition_back";
    case Statistic::measure:
      return rising ? "rise" : "fall";
  }
  return "";
}

std::string none_kind(Statistic s) {
  return s == Statistic::fail ? "no_limit" : s == Statistic::bounce ? "no_transition" : "no_crossing";
}

std::string stat_name(Statistic s, BoundaryMeasure m) {
  return s == Statistic::fail     ? "failure fraction"
         : s == Statistic::bounce ? "bounce fraction among stable runs"
                                  : to_string(m) + " mean";
}

}  // namespace

nlohmann::json BoundarySpec::to_json() const {
  nlohmann::json j = grid.to_json();
  j["states_per_cell"] = starts;  // the starts a probe takes first; grid.states may be max_starts
  j["kind"] = "boundary";
  j["boundary"] = podia::to_json(settings);
  j["boundary"]["inner"] = inner().name;
  if (has_outer()) j["boundary"]["outer"] = grid.axes.front().name;
  j["boundary"]["grid_step"] =
      inner_points() > 1 ? (inner().values.back() - inner().values.front()) / (inner_points() - 1) : 0.0;
  std::vector<double> sv;
  for (int i : scan) sv.push_back(inner_value(i));
  j["boundary"]["scan"] = sv;
  return j;
}

BoundarySpec parse_boundary(const toml::table& doc, const std::string& base_dir) {
  BoundarySpec b;
  const toml::node* bt = doc.get("boundary");
  if (bt && !bt->is_table()) throw ConfigError("key 'boundary': must be a table");
  b.settings = resolve_boundary(bt ? bt->as_table() : nullptr);
  const toml::table rest = sweep_part(doc);
  b.grid = parse_sweep(rest, base_dir);
  SweepSpec& g = b.grid;
  b.starts = g.states;
  if (const int M = b.settings.max_starts; M > 0) {
    if (M < g.states)
      fail("boundary.max_starts", "must be 0 (off) or at least sweep.initial_states = " +
                                      std::to_string(g.states) + " (got " + std::to_string(M) + ")");
    if (!g.state_theta.empty() && M > g.states)
      fail("boundary.max_starts", "needs drawn starts: sweep.initial_states_file holds only " +
                                      std::to_string(g.states) + " (got " + std::to_string(M) + ")");
    g.states = M;  // runs are numbered for M starts a probe; probes take K of them first
  }
  if (g.perturb != Perturb::none)
    fail("perturb", "a boundary searches a grid; a Monte Carlo [perturb] table has none");
  if (g.axes.empty() || g.axes.size() > 2)
    fail("sweep", "a boundary needs one axis (the inner, searched along) or two (outer, inner); got " +
                      std::to_string(g.axes.size()));
  const Axis& in = g.axes.back();
  const std::string key = "sweep." + in.name;
  // the inner axis: a continuous number, given as a range
  std::string table = "model", name = in.name;
  if (const auto dot = in.name.find('.'); dot != std::string::npos)
    table = in.name.substr(0, dot), name = in.name.substr(dot + 1);
  const keys::Key* row = keys::find(table, name);
  if (!row || (row->type != "number" && row->type != "number or list"))
    fail(key,
         "the inner axis must be a continuous number (it is a " + std::string(row ? row->type : "?") + ")");
  const toml::table* sw = rest.get_as<toml::table>("sweep");
  const toml::node* node = sw ? sw->get(in.name) : nullptr;
  if (!node || !node->is_table() || in.values.size() < 2)
    fail(key,
         "the inner axis must be a range {from = a, to = b, steps = n} with n >= 2 (its steps are the coarse "
         "scan)");
  const double from = in.values.front(), to = in.values.back(), res = b.settings.resolution;
  if (!(res < to - from))
    fail("boundary.resolution", "must be below the inner range " + keys::number_text(to - from) + " (got " +
                                    keys::number_text(res) + ")");
  const double steps = std::round((to - from) / res);
  if (steps > 1e6) fail("boundary.resolution", "makes more than 1000000 grid points along " + in.name);
  const int n = int(steps) + 1;
  // the scan, snapped to the grid
  const std::vector<double> coarse = in.values;
  std::vector<double> fine(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    fine[std::size_t(i)] = from + (to - from) * double(i) / double(n - 1);  // as axis_values
  std::set<int> scan;
  for (double x : coarse) scan.insert(int(std::lround((x - from) / (to - from) * double(n - 1))));
  b.scan.assign(scan.begin(), scan.end());
  g.axes.back().values = std::move(fine);
  if (g.cells() > max_sweep_runs / g.states)
    fail("boundary.resolution", "makes a grid of more than 2^40 runs");
  // every grid value must make a valid cell (the scan's were checked by parse_sweep)
  for (int i = 0; i < n; ++i) (void)g.cell(i);
  g.group_engines.clear();
  if (g.groups() > 1)
    for (std::int64_t grp = 0; grp < g.groups(); ++grp) {
      const CellConfig c = g.cell(g.first_cell_of_group(grp));
      g.group_engines.push_back(engine_config(c.run, c.windows, c.rule));
    }
  return b;
}

ProbeValue probe_value(Statistic stat, BoundaryMeasure measure, std::span<const analysis::RunMeasures> runs,
                       double level) {
  const double nan = analysis::RunMeasures::nan;
  int stable = 0, bounce = 0;
  for (const auto& m : runs) {
    stable += m.failure == analysis::Failure::none;
    bounce += m.gait == analysis::Gait::bounce;
  }
  const int K = int(runs.size());
  const double binom = std::sqrt(level * (1 - level));
  switch (stat) {
    case Statistic::fail:
      return {K ? double(K - stable) / K : nan, K ? binom / std::sqrt(double(K)) : nan, K};
    case Statistic::bounce:
      return {stable ? double(bounce) / stable : nan, stable ? binom / std::sqrt(double(stable)) : nan,
              stable};
    case Statistic::measure: {
      double sum = 0, sq = 0;
      int c = 0;
      for (const auto& m : runs)
        if (const double v = measure_value(m, measure); std::isfinite(v)) sum += v, sq += v * v, ++c;
      if (c == 0) return {nan, nan, 0};
      const double mean = sum / c;
      const double var = c > 1 ? std::max(0.0, (sq - c * mean * mean) / (c - 1)) : nan;
      return {mean, std::sqrt(var / c), c};
    }
  }
  return {nan, nan, 0};
}

namespace {

/// One search's state, and its stages as methods (find_boundaries lists them): the probes so
/// far (in R), the brackets in flight and done, and where each column stands.
class Search {
 public:
  Search(const BoundarySpec& spec, const RoundRunner& run_round);
  /// Scans, seeds and bisects, round by round, until every column is complete.
  void bisect();
  /// More starts near crossings whose interval is wide (max_starts M > K).
  void grow_starts();
  /// The crossings, column by column, and their fits.
  BoundaryResult finish();

 private:
  enum class Col { waiting, working, complete };
  using Probe = std::pair<int, int>;  // (column, grid index)
  /// One round of grow_starts: the starts it takes each probe to, the brackets bisected again
  /// (with their new midpoints) and the resolved ones whose interval is wide.
  struct Growth {
    std::map<Probe, int> starts;
    std::vector<Bracket*> halve;
    std::set<std::int64_t> fresh;
    std::vector<std::pair<Bracket*, Crossing>> wide;
  };

  std::int64_t cell_of(int c, int i) const { return std::int64_t(c) * spec.inner_points() + i; }
  ProbeValue value(Statistic s, int c, int i) const {
    return probe_value(s, bm, R.probes.at(cell_of(c, i)), L);
  }
  /// -1 undefined, else whether the statistic at (br.column, i) is >= the level.
  int side(const Bracket& br, int i) const {
    const double v = value(br.stat, br.column, i).value;
    return std::isfinite(v) ? int(v >= L) : -1;
  }
  bool anchor(int c) const { return c % S == 0 || c == C - 1; }
  /// c -+ s (s the lowest set bit of c; the right one clipped to the last column).
  Probe parents(int c) const {
    const int s = c & -c;
    return {c - s, std::min(c + s, C - 1)};
  }
  std::size_t stat_index(Statistic st) const {
    return std::size_t(std::find(stats.begin(), stats.end(), st) - stats.begin());
  }
  std::string undefined_at(const Bracket& br, int i) const {
    return stat_name(br.stat, bm) + " undefined at " + spec.inner().name + " = " +
           keys::number_text(spec.inner_value(i));
  }

  std::map<std::int64_t, int> take(const std::map<Probe, int>& starts);
  void integrate(const std::set<Probe>& want);
  Crossing estimate(const Bracket& br) const;
  /// How far a crossing's interval reaches from probe from_i, stepping by `step` (see estimate).
  struct Reach {
    double held, bound;  // the farthest probe that does not differ; how far the interval may go
  };
  Reach reach(const Bracket& br, int from_i, int step, int scan_end) const;
  bool seeds_of(int c, std::vector<Bracket>& seeds) const;

  void complete_idle_columns();
  bool anchors_done() const;
  [[noreturn]] void no_crossing() const;
  void start_waiting_columns();
  std::set<Probe> round_probes() const;
  std::vector<Bracket> bisect_open();
  void bracket_scans(std::vector<Bracket>& still);
  void settle_seeds(std::vector<Bracket>& still);

  Growth plan_growth();
  void halve_again(const Growth& g);
  void refind_wide(const Growth& g, const std::map<std::int64_t, int>& added);

  const BoundarySpec& spec;
  const RoundRunner& run_round;
  const int C, K, M, n, S;
  const double L;
  const BoundaryMeasure bm;
  const std::vector<Statistic> stats;
  const double from, grid_step;
  BoundaryResult R;
  std::vector<Bracket> open, done;
  std::vector<std::vector<bool>> any;  // [column][statistic]: a crossing found
  std::vector<Col> col;
  std::set<int> scanning;                       // columns whose scan is in this round
  std::map<int, std::vector<Bracket>> seeding;  // columns whose seeds are being probed
};

Search::Search(const BoundarySpec& spec_, const RoundRunner& run_round_)
    : spec(spec_),
      run_round(run_round_),
      C(spec.columns()),
      K(spec.starts),
      M(spec.grid.states),
      n(spec.inner_points()),
      S(anchor_spacing(C)),
      L(spec.settings.level),
      bm(spec.settings.measure),
      stats(bm == BoundaryMeasure::limits ? std::vector<Statistic>{Statistic::fail, Statistic::bounce}
                                          : std::vector<Statistic>{Statistic::measure}),
      from(spec.inner().values.front()),
      grid_step((spec.inner().values.back() - from) / (n - 1)),
      any(std::size_t(C), std::vector<bool>(stats.size(), false)),
      col(std::size_t(C), Col::waiting) {
  R.column_runs.assign(std::size_t(C), 0);
  R.column_probes.assign(std::size_t(C), 0);
  for (int c = 0; c < C; ++c)
    if (anchor(c)) scanning.insert(c), col[std::size_t(c)] = Col::working;
}

/// One round: each probe (column, i) taken to `starts` runs (start k the grid's draw k), all
/// columns in one call; returns how many runs each probe's cell gained.
std::map<std::int64_t, int> Search::take(const std::map<Probe, int>& starts) {
  std::vector<std::int64_t> runs;
  std::map<std::int64_t, int> added;
  for (const auto& [ci, want] : starts) {
    const auto [c, i] = ci;
    const auto it = R.probes.find(cell_of(c, i));
    const int have = it == R.probes.end() ? 0 : int(it->second.size());
    if (want <= have) continue;
    for (int k = have; k < want; ++k) runs.push_back(spec.grid_run(c, i, k));
    added[cell_of(c, i)] = want - have;
    if (have == 0) ++R.column_probes[std::size_t(c)];
    R.column_runs[std::size_t(c)] += want - have;
  }
  if (runs.empty()) return added;
  const std::vector<analysis::RunMeasures> got = run_round(runs);
  if (got.size() != runs.size())
    throw std::logic_error("boundary: a round returned the wrong number of runs");
  auto next = got.begin();
  for (const auto& [cell, count] : added) {  // in the order the runs were listed: by cell
    auto& v = R.probes[cell];
    v.insert(v.end(), next, next + count);
    next += count;
  }
  R.runs += std::int64_t(runs.size());
  ++R.rounds;
  return added;
}

/// The search's round: every requested probe not yet integrated, K starts each.
void Search::integrate(const std::set<Probe>& want) {
  std::map<Probe, int> starts;
  for (const auto& ci : want) starts[ci] = K;
  take(starts);
}

/// The final bracket's estimate and interval.
Crossing Search::estimate(const Bracket& br) const {
  Crossing x;
  x.column = br.column;
  x.kind = kind_of(br.stat, br.rising);
  x.probes = br.probes;
  x.bracket_lo = spec.inner_value(br.a);
  x.bracket_hi = spec.inner_value(br.b);
  x.extra_runs = br.extra_runs;
  if (!br.dead.empty()) {
    x.note = br.dead;
    return x;
  }
  const ProbeValue va = value(br.stat, br.column, br.a), vb = value(br.stat, br.column, br.b);
  const double xa = x.bracket_lo, xb = x.bracket_hi;
  x.estimate = xa + (L - va.value) / (vb.value - va.value) * (xb - xa);
  // the local slope: a line through the column's probes near the final bracket
  const int span = std::max(4, (br.B - br.A) / 4);
  std::vector<double> px, py;
  for (int i = std::max(br.A, br.a - span); i <= std::min(br.B, br.b + span); ++i)
    if (R.probes.count(cell_of(br.column, i)))
      if (const double v = value(br.stat, br.column, i).value; std::isfinite(v))
        px.push_back(spec.inner_value(i)), py.push_back(v);
  double half = analysis::RunMeasures::nan;
  if (px.size() >= 2) {
    Eigen::MatrixXd A(Eigen::Index(px.size()), 2);
    Eigen::VectorXd y(Eigen::Index(px.size()));
    for (std::size_t i = 0; i < px.size(); ++i)
      A(Eigen::Index(i), 0) = 1, A(Eigen::Index(i), 1) = px[i], y(Eigen::Index(i)) = py[i];
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(y);
    const double slope = c(1), spread = std::max(va.spread, vb.spread);
    if ((slope > 0) == br.rising && slope != 0 && std::isfinite(spread))
      half = 1.96 * spread / std::abs(slope);
  }
  const Reach down = reach(br, br.a, -1, br.A), up = reach(br, br.b, +1, br.B);
  const double lo = std::isfinite(half) ? std::min(xa, x.estimate - half) : down.bound;
  const double hi = std::isfinite(half) ? std::max(xb, x.estimate + half) : up.bound;
  x.lo = std::max(down.bound, std::min(lo, down.held));
  x.hi = std::min(up.bound, std::max(hi, up.held));
  return x;
}

// The interval holds every probe next to the bracket whose statistic does not differ from the
// level (|value - L| <= 1.96 spread: a flat stretch, a few stable runs), up to the first that
// does or is undefined, and reaches no further than the scan bracket widened over them (a
// differing probe inside the scan bracket bounds it more tightly).
Search::Reach Search::reach(const Bracket& br, int from_i, int step, int scan_end) const {
  Reach r{spec.inner_value(from_i), spec.inner_value(scan_end)};
  for (int i = from_i + step; i >= 0 && i < spec.inner_points(); i += step) {
    if (!R.probes.count(cell_of(br.column, i))) continue;
    const ProbeValue v = value(br.stat, br.column, i);
    const bool differs =
        !std::isfinite(v.value) || !std::isfinite(v.spread) || std::abs(v.value - L) > 1.96 * v.spread;
    const bool inside = step < 0 ? i >= scan_end : i <= scan_end;
    if (differs) {
      if (inside) r.bound = spec.inner_value(i);
      return r;
    }
    r.held = spec.inner_value(i);
    if (!inside) r.bound = r.held;
  }
  return r;
}

/// The seeds of column c from its parents' final brackets (false: scan it instead).
bool Search::seeds_of(int c, std::vector<Bracket>& seeds) const {
  const auto [p1, p2] = parents(c);
  std::map<std::pair<Statistic, bool>, std::vector<const Bracket*>> mine[2];
  // a statistic that crosses in one parent only: scan (neither: none here either)
  for (std::size_t si = 0; si < stats.size(); ++si)
    if (any[std::size_t(p1)][si] != any[std::size_t(p2)][si]) return false;
  for (const Bracket& br : done)
    if (br.column == p1 || br.column == p2) {
      if (!br.dead.empty()) return false;
      mine[br.column == p1 ? 0 : 1][{br.stat, br.rising}].push_back(&br);
    }
  if (mine[0].size() != mine[1].size()) return false;
  for (auto& [key, r0] : mine[0]) {
    auto it = mine[1].find(key);
    if (it == mine[1].end() || it->second.size() != r0.size()) return false;
    auto by_a = [](const Bracket* x, const Bracket* y) { return x->a < y->a; };
    std::sort(r0.begin(), r0.end(), by_a);
    std::sort(it->second.begin(), it->second.end(), by_a);
    for (std::size_t o = 0; o < r0.size(); ++o) {
      const double e1 = (estimate(*r0[o]).estimate - from) / grid_step;
      const double e2 = (estimate(*it->second[o]).estimate - from) / grid_step;
      if (!std::isfinite(e1) || !std::isfinite(e2)) return false;
      const double e = e1 + (e2 - e1) * double(c - p1) / double(p2 - p1);
      int a = std::max(0, int(std::floor(e)) - seed_margin),
          b = std::min(n - 1, int(std::ceil(e)) + seed_margin);
      if (b - a < 2) a = std::max(0, b - 2), b = std::min(n - 1, a + 2);
      Bracket br{c, key.first, a, b, a, b, key.second, 2, {}};
      br.moves = 0;
      seeds.push_back(br);
    }
  }
  // seeds of one statistic must not overlap
  for (std::size_t i = 0; i < seeds.size(); ++i)
    for (std::size_t k = i + 1; k < seeds.size(); ++k)
      if (seeds[i].stat == seeds[k].stat && seeds[i].a <= seeds[k].b && seeds[k].a <= seeds[i].b)
        return false;
  return true;
}

/// Columns with nothing in flight are complete.
void Search::complete_idle_columns() {
  std::vector<int> busy(std::size_t(C), 0);
  for (const Bracket& br : open) ++busy[std::size_t(br.column)];
  for (int c = 0; c < C; ++c)
    if (col[std::size_t(c)] == Col::working && !busy[std::size_t(c)] && !scanning.count(c) &&
        !seeding.count(c))
      col[std::size_t(c)] = Col::complete;
}

bool Search::anchors_done() const {
  bool all = true;
  for (int c = 0; c < C; ++c) all = all && (!anchor(c) || col[std::size_t(c)] == Col::complete);
  return all;
}

void Search::no_crossing() const {
  std::string what;
  for (Statistic st : stats) what += (what.empty() ? "" : " or the ") + stat_name(st, bm);
  throw ConfigError("boundary: no crossing of the " + what + " at level " + keys::number_text(L) + " in " +
                    spec.inner().name + " " + keys::number_text(spec.inner().values.front()) + " .. " +
                    keys::number_text(spec.inner().values.back()) +
                    " in any column (widen the range or change the level)");
}

/// The columns whose parents are both complete start: seeded from them, or else scanned.
void Search::start_waiting_columns() {
  for (int c = 0; c < C; ++c) {
    if (col[std::size_t(c)] != Col::waiting) continue;
    const auto [p1, p2] = parents(c);
    if (col[std::size_t(p1)] != Col::complete || col[std::size_t(p2)] != Col::complete) continue;
    col[std::size_t(c)] = Col::working;
    std::vector<Bracket> seeds;
    if (seeds_of(c, seeds))
      seeding[c] = std::move(seeds);
    else
      scanning.insert(c);
  }
}

/// This round's probes: the open brackets' midpoints, the scans and the seeds' ends.
std::set<Search::Probe> Search::round_probes() const {
  std::set<Probe> want;
  for (const Bracket& br : open)
    if (br.b - br.a > 1) want.insert({br.column, (br.a + br.b) / 2});
  for (int c : scanning)
    for (int i : spec.scan) want.insert({c, i});
  for (const auto& [c, seeds] : seeding)
    for (const Bracket& br : seeds) want.insert({c, br.a}), want.insert({c, br.b});
  return want;
}

/// Bisection: each open bracket keeps the half whose ends differ in side; those at the
/// resolution, or that met an undefined probe, are done.
std::vector<Bracket> Search::bisect_open() {
  std::vector<Bracket> still;
  for (Bracket& br : open) {
    if (br.b - br.a <= 1) {
      done.push_back(br);
      continue;
    }
    const int m = (br.a + br.b) / 2;
    ++br.probes;
    const double fm = value(br.stat, br.column, m).value;
    if (!std::isfinite(fm)) {
      br.dead = undefined_at(br, m);
      done.push_back(br);
      continue;
    }
    ((fm >= L) == br.rising ? br.b : br.a) = m;
    still.push_back(br);
  }
  return still;
}

/// New brackets: between neighbouring scan probes of different sides.
void Search::bracket_scans(std::vector<Bracket>& still) {
  for (int c : scanning)
    for (std::size_t si = 0; si < stats.size(); ++si)
      for (std::size_t j = 0; j + 1 < spec.scan.size(); ++j) {
        const int a = spec.scan[j], b = spec.scan[j + 1];
        const double fa = value(stats[si], c, a).value, fb = value(stats[si], c, b).value;
        if (!std::isfinite(fa) || !std::isfinite(fb) || (fa >= L) == (fb >= L)) continue;
        still.push_back({c, stats[si], a, b, a, b, fb >= L, 2, {}});
        any[std::size_t(c)][si] = true;
      }
}

/// Seeds that hold become brackets; one on one side of the level moves that way; a column with
/// a seed that can do neither is scanned next round.
void Search::settle_seeds(std::vector<Bracket>& still) {
  std::map<int, std::vector<Bracket>> moving;
  for (auto& [c, seeds] : seeding) {
    bool fails = false, all_hold = true;
    std::vector<Bracket> next;
    for (Bracket br : seeds) {
      const int sa = side(br, br.a), sb = side(br, br.b);
      if (sa < 0 || sb < 0 || (sa == int(br.rising) && sb != int(br.rising))) {
        fails = true;  // undefined, or a crossing the other way inside
        break;
      }
      if (sa != sb) {
        next.push_back(br);
        continue;
      }
      all_hold = false;
      const int w = br.b - br.a;
      const bool left = sa == int(br.rising);  // both ends past the crossing: it lies lower
      if (br.moves >= seed_moves || (left ? br.a == 0 : br.b == n - 1)) {
        fails = true;
        break;
      }
      ++br.moves;
      if (left)
        br.b = br.a, br.a = std::max(0, br.a - w);
      else
        br.a = br.b, br.b = std::min(n - 1, br.b + w);
      br.A = std::min(br.A, br.a), br.B = std::max(br.B, br.b);
      ++br.probes;
      next.push_back(br);
    }
    if (fails) {
      scanning.insert(c);
      continue;
    }
    if (!all_hold) {
      moving[c] = std::move(next);
      continue;
    }
    for (const Bracket& br : next) {
      still.push_back(br);
      any[std::size_t(c)][stat_index(br.stat)] = true;
    }
  }
  seeding = std::move(moving);
}

// Columns in levels. Anchors (every S-th column and the last) are scanned. Every other column c
// waits for its two parents, c -+ s (s the lowest set bit of c; the right one clipped to the
// last column), which lie on a coarser level: once both are complete, c is seeded from them.
// For each of their crossings (the same kinds, the same number of each, all resolved), the seed
// is the parents' estimates interpolated linearly to c, -+ `seed_margin` grid steps, probed at
// both ends in one round. A seed whose ends lie on one side of the level moves that way (the
// next bracket as wide again, beyond the end it probed; up to `seed_moves` times). Seeds that
// hold are bisected; a column with one that cannot (a range end, a wrong-way or undefined end,
// parents that differ) is scanned like an anchor. Levels overlap: a column starts as soon as
// its parents are done, so every round holds probes of many columns.
void Search::bisect() {
  for (;;) {
    complete_idle_columns();  // and the columns they were waiting for start
    if (anchors_done() && done.empty() && open.empty()) no_crossing();
    start_waiting_columns();
    const std::set<Probe> want = round_probes();
    if (want.empty() && open.empty()) {
      bool all = true;
      for (int c = 0; c < C; ++c) all = all && col[std::size_t(c)] == Col::complete;
      if (all) break;
      continue;  // columns just completed: their children start next pass
    }
    integrate(want);
    std::vector<Bracket> still = bisect_open();
    bracket_scans(still);
    scanning.clear();
    settle_seeds(still);
    open = std::move(still);
  }
}

/// What one round of grow_starts takes: the brackets re-found wider than a grid step, bisected
/// again (a new midpoint takes as many starts as its bracket's ends have), and the probes inside
/// each wide interval (its final bracket's ends among them), their starts doubled up to M.
Search::Growth Search::plan_growth() {
  Growth g;
  for (Bracket& br : done)
    if (br.dead.empty() && br.b - br.a > 1) {
      const int m = (br.a + br.b) / 2;
      g.halve.push_back(&br);
      if (R.probes.count(cell_of(br.column, m))) continue;
      g.fresh.insert(cell_of(br.column, m));
      const int ends = int(std::max(R.probes.at(cell_of(br.column, br.a)).size(),
                                    R.probes.at(cell_of(br.column, br.b)).size()));
      int& want = g.starts[{br.column, m}];
      want = std::max(want, ends);
    }
  for (Bracket& br : done) {
    if (!br.dead.empty() || br.b - br.a > 1) continue;
    const Crossing x = estimate(br);
    if (!x.resolved() || !(x.hi - x.lo > 2 * grid_step * (1 + 1e-9))) continue;
    bool grows = false;
    for (int i = 0; i < n; ++i)
      if (const double v = spec.inner_value(i); v >= x.lo && v <= x.hi)
        if (const auto it = R.probes.find(cell_of(br.column, i));
            it != R.probes.end() && int(it->second.size()) < M)
          g.starts[{br.column, i}] = std::min(M, 2 * int(it->second.size())), grows = true;
    if (grows) g.wide.push_back({&br, x});
  }
  return g;
}

/// The re-found brackets keep the half whose ends differ in side.
void Search::halve_again(const Growth& g) {
  for (Bracket* brp : g.halve) {
    Bracket& br = *brp;
    const int m = (br.a + br.b) / 2;
    ++br.probes;
    if (g.fresh.count(cell_of(br.column, m)))  // a probe is counted as K starts in `probes`
      br.extra_runs += std::int64_t(R.probes.at(cell_of(br.column, m)).size()) - K;
    const int sm = side(br, m);
    if (sm < 0) {
      br.dead = undefined_at(br, m);
      continue;
    }
    (sm == int(br.rising) ? br.b : br.a) = m;
  }
}

/// A wide crossing counts the starts its probes gained; one whose bracket's ends now agree in
/// side takes the column's probed pair nearest its estimate that differs (or ends unresolved).
void Search::refind_wide(const Growth& g, const std::map<std::int64_t, int>& added) {
  for (auto& [brp, x] : g.wide) {
    Bracket& br = *brp;
    for (int i = 0; i < n; ++i)
      if (const double v = spec.inner_value(i); v >= x.lo && v <= x.hi)
        if (const auto it = added.find(cell_of(br.column, i)); it != added.end()) br.extra_runs += it->second;
    if (side(br, br.a) == int(!br.rising) && side(br, br.b) == int(br.rising)) continue;
    // the probed pair of the column nearest the old estimate whose sides differ the bracket's way
    std::vector<int> probed;
    for (int i = 0; i < n; ++i)
      if (R.probes.count(cell_of(br.column, i)) && side(br, i) >= 0) probed.push_back(i);
    int best = -1;
    double best_d = 0;
    for (std::size_t j = 0; j + 1 < probed.size(); ++j) {
      const int p = probed[j], q = probed[j + 1];
      if (side(br, p) != int(!br.rising) || side(br, q) != int(br.rising)) continue;
      const double d = std::abs(0.5 * (spec.inner_value(p) + spec.inner_value(q)) - x.estimate);
      if (best < 0 || d < best_d) best = int(j), best_d = d;
    }
    if (best < 0) {
      br.dead = "with more starts no probed pair of the column brackets the level";
      continue;
    }
    br.a = probed[std::size_t(best)], br.b = probed[std::size_t(best) + 1];
    br.A = std::min(br.A, br.a), br.B = std::max(br.B, br.b);
  }
}

// More starts near crossings (max_starts M > K): while a crossing's interval is wider than 2
// grid steps, the probes inside it (its final bracket's ends among them) double their starts, up
// to M, all such probes of all columns in one round. A bracket whose ends then agree in side
// takes the column's probed pair nearest its estimate that differs (or ends unresolved), and is
// bisected again in the same rounds, a new probe taking as many starts as its bracket's ends have.
void Search::grow_starts() {
  for (int growth = 0; M > K && growth < 64; ++growth) {
    const Growth g = plan_growth();
    if (g.starts.empty() && g.halve.empty()) break;
    const std::map<std::int64_t, int> added = take(g.starts);
    halve_again(g);
    refind_wide(g, added);
  }
}

BoundaryResult Search::finish() {
  std::vector<std::vector<Crossing>> by_column(static_cast<std::size_t>(C));
  for (const Bracket& br : done) by_column[std::size_t(br.column)].push_back(estimate(br));
  for (int c = 0; c < C; ++c) {
    auto& v = by_column[std::size_t(c)];
    for (std::size_t si = 0; si < stats.size(); ++si)
      if (!any[std::size_t(c)][si]) {
        Crossing x;
        x.column = c;
        x.kind = none_kind(stats[si]);
        x.note =
            "no crossing of the " + stat_name(stats[si], bm) + " at " + keys::number_text(L) + " in range";
        v.push_back(x);
      }
    std::stable_sort(v.begin(), v.end(), [](const Crossing& p, const Crossing& q) {
      const double a = p.resolved() ? p.estimate : p.bracket_lo, b = q.resolved() ? q.estimate : q.bracket_lo;
      if (std::isnan(a) != std::isnan(b)) return std::isnan(b);  // the "none"s last
      return a < b;
    });
    R.crossings.insert(R.crossings.end(), v.begin(), v.end());
  }
  R.fits = fit_boundaries(spec, R.crossings);
  return std::move(R);
}

}  // namespace

BoundaryResult find_boundaries(const BoundarySpec& spec, const RoundRunner& run_round) {
  Search search(spec, run_round);
  search.bisect();
  search.grow_starts();
  return search.finish();
}

std::vector<BoundaryFit> fit_boundaries(const BoundarySpec& spec, const std::vector<Crossing>& crossings) {
  std::vector<BoundaryFit> fits;
  if (!spec.has_outer()) return fits;
  const auto& outer = spec.grid.axes.front().values;
  for (const char* kind : {"lower", "upper", "transition", "transition_back", "rise", "fall"}) {
    BoundaryFit f;
    f.kind = kind;
    f.curve.along = outer;
    f.curve.value.assign(outer.size(), analysis::RunMeasures::nan);
    bool seen = false;
    for (const Crossing& x : crossings)  // the first crossing of this kind in each column
      if (x.kind == kind && x.resolved() && std::isnan(f.curve.value[std::size_t(x.column)]))
        f.curve.value[std::size_t(x.column)] = x.estimate, seen = true;
    if (!seen) continue;
    analysis::fit_line(f.curve);
    // standard errors of the line: s^2 = SS_res / (n - 2), se(slope) = s / sqrt(Sxx)
    f.slope_se = f.intercept_se = analysis::RunMeasures::nan;
    double n = 0, mx = 0, sxx = 0, ss = 0, sx2 = 0;
    for (std::size_t i = 0; i < outer.size(); ++i)
      if (std::isfinite(f.curve.value[i])) n += 1, mx += outer[i];
    if (n > 2 && std::isfinite(f.curve.slope)) {
      mx /= n;
      for (std::size_t i = 0; i < outer.size(); ++i)
        if (const double v = f.curve.value[i]; std::isfinite(v)) {
          const double r = v - (f.curve.slope * outer[i] + f.curve.intercept);
          ss += r * r, sxx += (outer[i] - mx) * (outer[i] - mx), sx2 += outer[i] * outer[i];
        }
      const double s2 = ss / (n - 2);
      f.slope_se = std::sqrt(s2 / sxx);
      f.intercept_se = std::sqrt(s2 * sx2 / (n * sxx));
    }
    fits.push_back(std::move(f));
  }
  return fits;
}

nlohmann::json to_json(const BoundaryFit& f) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j = analysis::to_json(f.curve);
  j["kind"] = f.kind;
  j["slope_se"] = num(f.slope_se);
  j["intercept_se"] = num(f.intercept_se);
  j["slope_interval"] = {num(f.curve.slope - 1.96 * f.slope_se), num(f.curve.slope + 1.96 * f.slope_se)};
  return j;
}

}  // namespace podia
