#include "apps/converge_cmd.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/driver.hpp"
#include "apps/files.hpp"
#include "apps/out_folder.hpp"
#include "config/run_config.hpp"
#include "ensemble/simulate.hpp"
#include "presets/presets.hpp"
#if PODIA_HAVE_RENDER
#include "render/convergence.hpp"
#endif

#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {
namespace {

/// "0.04,0.02,0.01": each a finite number > 0, none twice; returned largest first.
std::vector<double> parse_dts(const std::string& text) {
  std::vector<double> out;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    const bool blank = item.find_first_not_of(" \t") == std::string::npos;
    if (blank || end == item.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v) || !(v > 0))
      throw ConfigError("--dts '" + text + "': '" + item + "' is not a step > 0 (give e.g. 0.04,0.02,0.01)");
    out.push_back(v);
    at = comma + 1;
  }
  std::sort(out.begin(), out.end(), [](double a, double b) { return a > b; });
  if (std::adjacent_find(out.begin(), out.end()) != out.end())
    throw ConfigError("--dts '" + text + "': a step appears twice");
  if (out.size() < 2) throw ConfigError("--dts '" + text + "': needs at least two steps for an order");
  return out;
}

/// One dt of the ladder (or the reference) and what it gave.
struct Rung {
  double dt = 0, dt_used = 0;
  std::size_t samples = 0;  ///< rows compared with the reference (t > 0)
  double err_x = NAN, err_y = NAN, err_speed = NAN, err_height = NAN, err_p = NAN, order = NAN;
  driver::RunOutput run;
  double err() const { return std::max(err_x, err_y); }
};

driver::RunOutput run_at(const ConvergeArgs& a, double dt, double sample_dt) {
  std::vector<std::string> sets = a.sets;
  sets.push_back("dt=" + exact(dt));
  sets.push_back("sample_dt=" + exact(sample_dt));
  return driver::simulate_run(driver::resolve_run_request({a.preset, "", sets}));
}

/// Max |a - b| over samples 1 .. n - 1 of column `col`.
double max_diff(const SimulateResult& a, const SimulateResult& b, std::size_t n, std::size_t col) {
  double e = 0;
  for (std::size_t i = 1; i < n; ++i)
    e = std::max(e, std::abs(a.samples[i * a.columns() + col] - b.samples[i * b.columns() + col]));
  return e;
}

std::string cell(double v) { return std::isfinite(v) ? exact(v) : std::string("nan"); }

}  // namespace

int run_converge(const ConvergeArgs& a) {
  if (a.preset.empty()) throw ConfigError("converge: give --preset NAME (a simulate preset)");
  if (!presets::run_preset(a.preset)) {
    throw ConfigError("--preset '" + a.preset + "': not a simulate preset (" +
                      presets::joined(presets::run_preset_names()) + ")");
  }
  if (!(std::isfinite(a.tol) && a.tol > 0)) throw ConfigError("--tol: must be a number > 0");
  if (!a.out.empty()) {
    check_out(a.out);
    // refused now, before the runs, not after them
    if (holds_sweep(a.out) || holds_run(a.out))
      throw ConfigError("--out '" + a.out + "': holds a podia sweep or run; converge needs its own folder");
  }
  const std::vector<double> dts = parse_dts(a.dts_given ? a.dts : "0.04,0.02,0.01,0.005,0.0025");
  const double dt_ref = dts.back() / 4;
  // the preset with the user's keys: its sample_dt and t_end hold for every rung
  const SimulateConfig base = driver::resolve_run_request({a.preset, "", a.sets});
  const double sample_dt = base.run.sample_dt, t_end = base.run.t_end;
  {
    double steps = 0;
    for (double dt : dts) steps += t_end / dt;
    steps += t_end / dt_ref;
    driver::check_estimate("converge of t_end = " + exact(t_end), {2 * steps, 0}, 2e9, 4e9, a.allow_large);
  }
  // every rung resolves before any runs: a refused dt (stiffness) is named now
  for (double dt : dts) {
    std::vector<std::string> sets = a.sets;
    sets.push_back("dt=" + exact(dt));
    driver::resolve_run_request({a.preset, "", sets});
  }
  const driver::RunOutput ref = run_at(a, dt_ref, sample_dt);
  // a reference that stops before its first sample (a run that fails at once) leaves nothing
  // to compare: every error would read 0
  if (ref.result.rows() < 2) {
    const auto g = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", v);
      return std::string(b);
    };
    if (ref.verdict.failure == analysis::Failure::none)
      throw ConfigError("converge: the reference run has no sample after t = 0 (sample_dt = " + g(sample_dt) +
                        ", t_end = " + g(t_end) + "): nothing to compare");
    throw ConfigError("converge: the reference run (dt = " + g(dt_ref) + ") failed (" +
                      std::string(analysis::to_string(ref.verdict.failure)) +
                      " at t = " + g(ref.verdict.failure_time) +
                      ") before its first sample at t = " + g(sample_dt) + ": nothing to compare");
  }
  std::vector<Rung> rungs;
  for (double dt : dts) {
    Rung r;
    r.dt = dt;
    r.run = run_at(a, dt, sample_dt);
    r.dt_used = r.run.result.dt_used;
    const SimulateResult &s = r.run.result, &q = ref.result;
    const std::size_t n = std::min(s.rows(), q.rows());
    r.samples = n > 0 ? n - 1 : 0;
    r.err_x = max_diff(s, q, n, 1);
    r.err_y = max_diff(s, q, n, 2);
    r.err_speed = std::abs(r.run.verdict.mean_speed - ref.verdict.mean_speed);
    r.err_height = std::abs(r.run.verdict.mean_height - ref.verdict.mean_height);
    r.err_p = std::abs(r.run.verdict.mean_p - ref.verdict.mean_p);
    if (!rungs.empty()) {
      const Rung& c = rungs.back();
      r.order = std::log(c.err() / r.err()) / std::log(c.dt / r.dt);
    }
    rungs.push_back(std::move(r));
  }
  // least squares: log10 err = intercept + order log10 dt, over the rungs with an error > 0
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  for (const Rung& r : rungs) {
    if (!(r.err() > 0 && std::isfinite(r.err()))) continue;
    const double x = std::log10(r.dt), y = std::log10(r.err());
    sx += x, sy += y, sxx += x * x, sxy += x * y, m += 1;
  }
  const double order = m >= 2 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
  const double intercept = m >= 2 ? (sy - order * sx) / m : NAN;
  const double dt_tol = order > 0 ? std::pow(10.0, (std::log10(a.tol) - intercept) / order) : NAN;

  std::printf("podia converge: %s, t_end = %g, sample_dt = %g, reference dt = %g (%zu samples)\n",
              a.preset.c_str(), t_end, sample_dt, dt_ref, ref.result.rows() > 0 ? ref.result.rows() - 1 : 0);
  // dt_used: the step the stiffness refinement took (a ladder's coarse rungs may all refine to it)
  std::printf("%10s %10s %11s %11s %7s %11s %11s %11s\n", "dt", "dt_used", "err_x", "err_y", "order",
              "err_speed", "err_height", "err_mean_p");
  for (const Rung& r : rungs)
    std::printf("%10g %10g %11.3e %11.3e %7.3f %11.3e %11.3e %11.3e\n", r.dt, r.dt_used, r.err_x, r.err_y,
                r.order, r.err_speed, r.err_height, r.err_p);
  std::printf("least-squares order %.3f; dt for a max error of %g in x and y: %.4g\n", order, a.tol, dt_tol);
  if (a.out.empty()) return 0;

  const auto lock = claim_out(a.out);
  if (holds_sweep(a.out) || holds_run(a.out))
    throw ConfigError("--out '" + a.out + "': holds a podia sweep or run; converge needs its own folder");
  if (!a.images) io::remove_file(std::filesystem::path(a.out) / "convergence.png");  // not an old one
  OutputSet files{a.out};
  {
    auto& csv = files.open("convergence.csv");
    csv << "dt,dt_used,samples,err_x,err_y,order,err_mean_speed,err_mean_height,err_mean_p\n";
    for (const Rung& r : rungs)
      csv << exact(r.dt) << ',' << exact(r.dt_used) << ',' << std::to_string(r.samples) << ','
          << cell(r.err_x) << ',' << cell(r.err_y) << ',' << cell(r.order) << ',' << cell(r.err_speed) << ','
          << cell(r.err_height) << ',' << cell(r.err_p) << '\n';
  }
  {
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    nlohmann::json j;
    j["podia_version"] = PODIA_VERSION;
    j["command"] = "converge";
    j["preset"] = a.preset;
    j["set"] = a.sets;
    j["dts"] = dts;
    j["reference_dt"] = dt_ref;
    j["reference_dt_used"] = ref.result.dt_used;
    j["sample_dt"] = sample_dt;
    j["t_end"] = t_end;
    j["error"] = "max over the samples t = k sample_dt > 0 of |x - x_ref| and of |y - y_ref|";
    j["order"] = num(order);
    j["intercept"] = num(intercept);
    j["fit"] = "log10 max(err_x, err_y) = intercept + order log10 dt, least squares";
    j["tol"] = a.tol;
    j["dt_for_tol"] = num(dt_tol);
    files.open("convergence.json") << j.dump(2) << '\n';
  }
#if PODIA_HAVE_RENDER
  if (a.images) {
    render::ConvergencePlot plot;
    char title[160];
    std::snprintf(title, sizeof title, "podia converge: %s, t_end = %g, sample_dt = %g, reference dt = %g",
                  a.preset.c_str(), t_end, sample_dt, dt_ref);
    plot.title = title;
    for (const Rung& r : rungs) {
      plot.dt.push_back(r.dt);
      plot.err_x.push_back(r.err_x);
      plot.err_y.push_back(r.err_y);
    }
    plot.slope = order;
    plot.intercept = intercept;
    plot.tol = a.tol;
    files.open("convergence.png") << render::convergence_png(plot);
  }
#endif
  files.commit();
  std::printf("-> %s\n", a.out.c_str());
  return 0;
}

}  // namespace podia
