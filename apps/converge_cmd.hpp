#pragma once
#include <string>
#include <vector>

namespace podia {

struct ConvergeArgs {
  std::string preset, out;
  std::vector<std::string> sets;
  std::string dts;         ///< comma-separated ladder (when dts_given)
  bool dts_given = false;  ///< else 0.04, 0.02, 0.01, 0.005, 0.0025
  double tol = 1e-3;       ///< the max sample error in x and y to find a dt for
  bool images = true;
  bool allow_large = false;  ///< lift the cap on estimated steps
};

/// `podia converge`: runs a simulate preset at a ladder of dt and at a reference dt (a quarter
/// of the finest), all sampled at the same times (the preset's sample_dt: dense output makes
/// any dt sample there), and reports for each dt the max error in x and y over the samples and
/// in the measures mean_speed, mean_height, mean_p against the reference; the observed order
/// between successive dts, the least-squares order, and the dt the fit gives for `tol`.
/// Prints the table; with --out writes convergence.csv, convergence.json and convergence.png
/// (each whole or not at all, after every run has finished).
int run_converge(const ConvergeArgs& a);

}  // namespace podia
