// Cell statistics and stability limits of a phase diagram (see cells.hpp for definitions).
#include "analysis/cells.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace podia::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Mean and sample std (n - 1) of the finite values of `get` over stable runs.
template <class Get>
void moments(std::span<const RunMeasures> runs, Get get, double& mean, double* std_out) {
  double sum = 0;
  int n = 0;
  for (const auto& r : runs) {
    const double v = get(r);
    if (r.gait != Gait::unstable && std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  mean = n > 0 ? sum / n : nan;
  if (!std_out) return;
  if (n < 2) {
    *std_out = nan;
    return;
  }
  double ss = 0;
  for (const auto& r : runs) {
    const double v = get(r);
    if (r.gait != Gait::unstable && std::isfinite(v)) ss += (v - mean) * (v - mean);
  }
  *std_out = std::sqrt(ss / (n - 1));
}

}  // namespace

CellStats cell_stats(std::span<const RunMeasures> runs) {
  CellStats c{};
  c.runs = static_cast<int>(runs.size());
  if (runs.empty()) {
    c.fail_fraction = c.crawl_fraction = c.bounce_fraction = nan;
    c.p_mean = c.p_std = c.speed_mean = c.speed_std = c.cost_mean = c.cot_mean = nan;
    return c;
  }
  int fail = 0, crawl = 0, bounce = 0;
  for (const auto& r : runs) {
    fail += r.gait == Gait::unstable;
    crawl += r.gait == Gait::crawl;
    bounce += r.gait == Gait::bounce;
  }
  c.fail_fraction = static_cast<double>(fail) / c.runs;
  c.crawl_fraction = static_cast<double>(crawl) / c.runs;
  c.bounce_fraction = static_cast<double>(bounce) / c.runs;
  moments(
      runs, [](const RunMeasures& r) { return r.mean_p; }, c.p_mean, &c.p_std);
  moments(
      runs, [](const RunMeasures& r) { return r.mean_speed; }, c.speed_mean, &c.speed_std);
  moments(
      runs, [](const RunMeasures& r) { return r.cost_of_locomotion; }, c.cost_mean, nullptr);
  moments(
      runs, [](const RunMeasures& r) { return r.cost_of_transport; }, c.cot_mean, nullptr);
  return c;
}

void fit_line(LimitCurve& curve) {
  curve.slope = curve.intercept = curve.r2 = nan;
  std::vector<int> idx;
  for (std::size_t i = 0; i < curve.value.size(); ++i) {
    if (std::isfinite(curve.along[i]) && std::isfinite(curve.value[i])) idx.push_back(static_cast<int>(i));
  }
  curve.points = static_cast<int>(idx.size());
  if (curve.points < 2) return;
  Eigen::MatrixXd A(curve.points, 2);
  Eigen::VectorXd v(curve.points);
  for (int k = 0; k < curve.points; ++k) {
    A(k, 0) = curve.along[idx[k]];
    A(k, 1) = 1.0;
    v(k) = curve.value[idx[k]];
  }
  if (A.col(0).maxCoeff() == A.col(0).minCoeff()) return;  // one a only: no slope
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(v);
  curve.slope = c(0);
  curve.intercept = c(1);
  const double ss_res = (A * c - v).squaredNorm();
  const double ss_tot = (v.array() - v.mean()).square().sum();
  curve.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
}

Limits stability_limits(std::span<const double> axis_a, std::span<const double> axis_b,
                        std::span<const CellStats> cells, double fail_threshold, double bounce_threshold) {
  const std::size_t na = axis_a.size(), nb = axis_b.size();
  if (cells.size() != na * nb)
    throw std::invalid_argument("stability_limits: cells.size() != axis_a.size() * axis_b.size()");
  for (std::size_t j = 1; j < nb; ++j) {
    if (!(axis_b[j] > axis_b[j - 1]))
      throw std::invalid_argument("stability_limits: axis_b must be strictly ascending");
  }

  Limits L;
  for (LimitCurve* c : {&L.lower, &L.upper, &L.boundary}) {
    c->along.assign(axis_a.begin(), axis_a.end());
    c->value.assign(na, nan);
  }
  auto mid = [&](std::size_t j) { return 0.5 * (axis_b[j - 1] + axis_b[j]); };  // b_{j-1}..b_j
  for (std::size_t ia = 0; ia < na; ++ia) {
    const CellStats* row = cells.data() + ia * nb;
    // NaN fail_fraction (an empty cell) is not stable.
    auto stable = [&](std::size_t j) { return row[j].fail_fraction < fail_threshold; };
    // On fine grids a cell's verdict is a small-sample estimate (K runs), so single cells
    // flip: a band may hold runs of up to `gap` unstable cells, and a band shorter than
    // `gap + 1` cells is noise, not the band. Both are 0 below 20 cells (exact bands).
    const std::size_t gap = nb / 20;
    std::size_t j0 = 0, j1 = 0;
    bool found = false;
    for (std::size_t start = 0; start < nb && !found;) {
      while (start < nb && !stable(start)) ++start;
      if (start == nb) break;
      std::size_t end = start;  // last stable cell of this band
      for (std::size_t k = start + 1; k < nb; ++k) {
        if (stable(k)) {
          end = k;
        } else if (k - end > gap) {
          break;
        }
      }
      if (end - start >= gap) {
        j0 = start;
        j1 = end;
        found = true;
      } else {
        start = end + 1;
      }
    }
    if (!found) continue;  // no stable band: no limits at this a
    if (j0 > 0) L.lower.value[ia] = mid(j0);
    if (j1 + 1 < nb) L.upper.value[ia] = mid(j1 + 1);
    for (std::size_t k = j0; k <= j1; ++k) {
      if (row[k].bounce_fraction >= bounce_threshold) {
        if (k > 0) L.boundary.value[ia] = mid(k);
        break;
      }
    }
  }
  fit_line(L.lower);
  fit_line(L.upper);
  fit_line(L.boundary);
  return L;
}

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

nlohmann::json to_json(const CellStats& c) {
  return {{"runs", c.runs},
          {"fail_fraction", num(c.fail_fraction)},
          {"crawl_fraction", num(c.crawl_fraction)},
          {"bounce_fraction", num(c.bounce_fraction)},
          {"p_mean", num(c.p_mean)},
          {"p_std", num(c.p_std)},
          {"speed_mean", num(c.speed_mean)},
          {"speed_std", num(c.speed_std)},
          {"cost_mean", num(c.cost_mean)},
          {"cot_mean", num(c.cot_mean)}};
}
void to_json(nlohmann::json& j, const CellStats& c) { j = to_json(c); }

nlohmann::json to_json(const LimitCurve& c) {
  nlohmann::json values = nlohmann::json::array();
  for (double v : c.value) values.push_back(num(v));
  return {{"along", c.along}, {"value", values},   {"slope", num(c.slope)}, {"intercept", num(c.intercept)},
          {"r2", num(c.r2)},  {"points", c.points}};
}
void to_json(nlohmann::json& j, const LimitCurve& c) { j = to_json(c); }

}  // namespace podia::analysis
