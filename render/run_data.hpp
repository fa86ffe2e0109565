#pragma once
/// One `podia simulate` folder: trajectory.csv, events.csv (optional), run.json (optional),
/// plus the geometry a picture needs (docs/model.md §1): body points, ground points, terrain.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/table.hpp"

namespace podia::render {

struct Terrain {
  std::string kind = "flat";  // flat | wavy | stairs
  double amplitude = 0, wavelength = 1, width = 1, height = 0;
  /// Height of the terrain at x: 0, a sin(2 pi x / lambda), or h floor(x / w).
  double y(double x) const;
  /// A polyline of the terrain over [x0, x1] with about `n` samples, risers drawn vertical.
  void outline(double x0, double x1, int n, std::vector<double>& xs, std::vector<double>& ys) const;
};

struct RunData {
  std::string dir;
  int feet = 0;
  std::vector<double> t, x, y, beta, W;           // per sample
  std::vector<std::vector<double>> theta, l, fa;  // [foot][sample]
  double spacing = 1, body_length = 0, l_min = 1, l_max = 2, direction = 1;
  double mg = 1.5, gamma = 50;  // from run.json (these defaults when absent)
  Terrain terrain;
  std::string label;   // preset name or "run"
  std::string params;  // "feet = 10, mg = 1.5, ..." for titles
  std::string status;  // "ok" or "failed: touch at t = ..."
  nlohmann::json run;  // run.json as read (empty object when absent)

  std::size_t samples() const { return t.size(); }
  /// d_n = (n - (N-1)/2) spacing
  double offset(int n) const { return (n - 0.5 * (feet - 1)) * spacing; }
};

/// The units a run figure is labelled in (docs/model.md, "Physical units"): one model length,
/// time and force is L, T, F of `len`, `time`, `force`. "model": all 1, no unit names.
/// "asterias": the paper's Table 1 (Asterias rubens) for this run's l_max, mg and gamma:
///   L = 8 mm / l_max (the longest tube foot is l_max), F = 45.4 mN / mg (mg is the wet weight,
///   4.625 g, the middle of 3.25-6 g), T = sqrt(gamma L / 9.81 m/s^2) (podia's mass is
///   mu = mg / gamma, so gravity is gamma L / T^2 in model units).
struct Units {
  std::string name = "model";
  double L = 1, T = 1, F = 1;
  std::string len, time, force;  // "mm", "s", "mN"; empty in model units
  bool physical() const { return !len.empty(); }
  /// `sym` with its unit for dimension 'L', 'T', 'F' or 'f' (1 / T): "$x$ (mm)"; `sym` alone in model units.
  std::string label(const std::string& sym, char dim) const;
};
/// "model" or "asterias" for run r; throws std::runtime_error naming the choices otherwise.
Units units_for(const std::string& name, const struct RunData& r);
/// The run with lengths times L, times times T, forces times F (angles unchanged).
RunData in_units(const RunData& r, const Units& u);

/// Reads DIR; throws std::runtime_error on a missing or malformed trajectory.csv.
RunData read_run(const std::string& dir);

/// Order parameter of one set of angles (docs/model.md §4): sort, a new cluster wherever the gap
/// to the previous angle exceeds eps, p = min(1, 2 / N_c). NaN angles are skipped.
double order_parameter(std::vector<double> angles, double eps);

}  // namespace podia::render
