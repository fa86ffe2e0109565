#include "render/run_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "render/plot.hpp"

namespace podia::render {

namespace fs = std::filesystem;

double Terrain::y(double x) const {
  if (kind == "wavy") return amplitude * std::sin(2 * std::numbers::pi * x / wavelength);
  if (kind == "stairs") return height * std::floor(x / width);
  return 0.0;
}

void Terrain::outline(double x0, double x1, int n, std::vector<double>& xs, std::vector<double>& ys) const {
  xs.clear();
  ys.clear();
  n = std::max(n, 2);
  if (kind == "stairs" && width > 0) {
    // corners only: each tread's start and end, so risers are exactly vertical
    double a = x0;
    while (a < x1) {
      const double next = std::min(x1, (std::floor(a / width + 1e-12) + 1) * width);
      xs.push_back(a), ys.push_back(y(a));
      xs.push_back(next), ys.push_back(y(a));
      a = next;
      if (xs.size() > 200000) break;
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * i / (n - 1);
    xs.push_back(x), ys.push_back(y(x));
  }
}

double order_parameter(std::vector<double> a, double eps) {
  std::erase_if(a, [](double v) { return !std::isfinite(v); });
  if (a.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(a.begin(), a.end());
  int clusters = 1;
  for (std::size_t i = 1; i < a.size(); ++i) clusters += (a[i] - a[i - 1]) > eps;
  return std::min(1.0, 2.0 / clusters);
}

RunData read_run(const std::string& dir) {
  RunData r;
  r.dir = dir;
  r.run = nlohmann::json::object();
  const fs::path jpath = fs::path(dir) / "run.json";
  if (fs::exists(jpath)) r.run = read_json(jpath.string());
  const Table t = Table::read((fs::path(dir) / "trajectory.csv").string());
  r.t = t.numbers("t");
  r.x = t.numbers("x");
  r.y = t.numbers("y");
  r.beta = t.numbers("beta");
  r.W = t.has("W") ? t.numbers("W") : std::vector<double>(r.t.size(), 0.0);
  r.theta = t.numbered("theta_");
  r.l = t.numbered("l_");
  r.fa = t.numbered("fa_");
  r.feet = int(r.theta.size());
  if (r.feet == 0) throw std::runtime_error(t.source() + ": no column 'theta_0'");
  if (int(r.l.size()) != r.feet)
    throw std::runtime_error(t.source() + ": " + std::to_string(r.feet) + " theta columns but " +
                             std::to_string(r.l.size()) + " l columns");
  if (r.fa.empty()) r.fa.assign(std::size_t(r.feet), std::vector<double>(r.t.size(), 0.0));
  if (int(r.fa.size()) != r.feet)  // (a damaged header once made render read past the fa columns)
    throw std::runtime_error(t.source() + ": " + std::to_string(r.feet) + " theta columns but " +
                             std::to_string(r.fa.size()) + " fa columns");
  if (r.t.empty()) throw std::runtime_error(t.source() + ": no samples");

  const nlohmann::json p = r.run.value("parameters", nlohmann::json::object());
  auto num = [&](const char* k, double d) {
    return p.contains(k) && p[k].is_number() ? p[k].get<double>() : d;
  };
  r.spacing = num("spacing", 1.0);
  r.body_length = num("body_length", r.feet * r.spacing);
  r.l_min = num("l_min", 1.0);
  r.l_max = num("l_max", 2.0);
  r.direction = num("direction", 1.0) < 0 ? -1.0 : 1.0;
  r.mg = num("mg", 1.5);
  r.gamma = num("gamma", 50.0);
  if (p.contains("feet") && p["feet"].is_number() && p["feet"].get<int>() != r.feet)
    throw std::runtime_error(jpath.string() + ": feet = " + std::to_string(p["feet"].get<int>()) +
                             " but trajectory.csv has " + std::to_string(r.feet) + " theta columns");
  r.terrain.kind = p.value("terrain", std::string("flat"));
  r.terrain.amplitude = num("wave_amplitude", 0.0);
  r.terrain.wavelength = num("wave_length", 1.0);
  r.terrain.width = num("stair_width", 1.0);
  r.terrain.height = num("stair_height", 0.0);

  r.label = r.run.value("preset", std::string());
  if (r.label.empty()) r.label = fs::path(dir).filename().string();
  std::string ps = "$N$ = " + std::to_string(r.feet);
  for (const char* k : {"mg", "gamma"})
    if (p.contains(k) && p[k].is_number()) ps += ", " + axis_symbol(k) + " = " + fmt_num(p[k].get<double>());
  if (p.contains("fmax") && p["fmax"].is_array() && !p["fmax"].empty()) {
    const auto& f = p["fmax"];
    bool same = true;
    for (const auto& e : f) same = same && e == f[0];
    ps += ", $F_{max}$ = " + (same ? fmt_num(f[0].get<double>()) : std::string("per-foot"));
  }
  ps += ", terrain " + r.terrain.kind;
  if (r.terrain.kind == "wavy")
    ps += " ($a$ = " + fmt_num(r.terrain.amplitude) + ", $lambda$ = " + fmt_num(r.terrain.wavelength) + ")";
  if (r.terrain.kind == "stairs")
    ps += " ($w$ = " + fmt_num(r.terrain.width) + ", $h$ = " + fmt_num(r.terrain.height) + ")";
  r.params = ps;
  if (r.run.contains("status") && r.run["status"].is_object()) {
    const auto& s = r.run["status"];
    if (s.value("failed", false)) {
      r.status = "failed: " + s.value("failure", std::string("?"));
      if (s.contains("failure_time") && s["failure_time"].is_number())
        r.status += " at t = " + fmt_num(s["failure_time"].get<double>());
    } else {
      r.status = "ok";
    }
  }
  return r;
}

std::string Units::label(const std::string& sym, char dim) const {
  if (!physical()) return sym;
  const std::string u = dim == 'L' ? len : dim == 'T' ? time : dim == 'F' ? force : dim == 'f' ? "Hz" : "";
  return u.empty() ? sym : sym + " (" + u + ")";
}

Units units_for(const std::string& name, const RunData& r) {
  Units u;
  u.name = name;
  if (name == "model") return u;
  if (name != "asterias") throw std::runtime_error("units: '" + name + "' (want model or asterias)");
  constexpr double kFootMaxMm = 8.0;          // Table 1: tube feet 1.25-8 mm long
  constexpr double kWeightMn = 4.625 * 9.81;  // Table 1: wet weight 3.25-6 g (the middle), in mN
  constexpr double kG = 9.81;                 // m/s^2
  u.L = kFootMaxMm / r.l_max;
  u.F = kWeightMn / r.mg;
  u.T = std::sqrt(r.gamma * u.L * 1e-3 / kG);
  u.len = "mm";
  u.time = "s";
  u.force = "mN";
  return u;
}

RunData in_units(const RunData& r0, const Units& u) {
  RunData r = r0;
  if (!u.physical()) return r;
  auto scale = [](std::vector<double>& v, double k) {
    for (double& e : v) e *= k;
  };
  scale(r.t, u.T);
  scale(r.x, u.L);
  scale(r.y, u.L);
  for (auto& v : r.l) scale(v, u.L);
  for (auto& v : r.fa) scale(v, u.F);
  scale(r.W, u.F * u.L);
  r.spacing *= u.L;
  r.body_length *= u.L;
  r.l_min *= u.L;
  r.l_max *= u.L;
  r.terrain.amplitude *= u.L;
  r.terrain.wavelength *= u.L;
  r.terrain.width *= u.L;
  r.terrain.height *= u.L;
  return r;
}

}  // namespace podia::render
