#include "ensemble/results_io.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace podia {
namespace {

void put(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

constexpr const char* kMeasures[] = {"x_displacement", "mean_speed", "mean_height", "max_abs_beta",
                                     "min_clearance",  "mean_p",     "frequency",   "peak_share",
                                     "y_std",          "band_amplitude", "cost_of_locomotion",
                                     "cost_of_transport", "mean_stroke"};

double* measure_field(analysis::RunMeasures& m, int i) {
  double* f[] = {&m.x_displacement, &m.mean_speed, &m.mean_height, &m.max_abs_beta, &m.min_clearance,
                 &m.mean_p, &m.frequency, &m.peak_share, &m.y_std, &m.band_amplitude,
                 &m.cost_of_locomotion, &m.cost_of_transport, &m.mean_stroke};
  return f[i];
}

template <class E>
E parse_enum(const std::string& s, std::initializer_list<E> all, const std::string& what) {
  for (E e : all)
    if (analysis::to_string(e) == s) return e;
  throw ConfigError("results.csv: unknown " + what + " '" + s + "'");
}

}  // namespace

std::string results_header(const SweepSpec& s) {
  std::string h = "run,cell";
  for (const Axis& a : s.axes) h += "," + a.name;
  h += ",state,status,failure,failure_time,gait";
  for (const char* m : kMeasures) h += std::string(",") + m;
  h += ",steps,strokes\n";
  return h;
}

void append_result(std::string& out, const SweepSpec& s, std::int64_t run, const analysis::RunMeasures& m) {
  const std::int64_t cell = run / s.states;
  out += std::to_string(run) + "," + std::to_string(cell);
  for (double x : s.coords(cell)) {
    out += ',';
    put(out, x);
  }
  // piecewise appends: GCC 12 warns falsely (-Wrestrict) on `out += "," + std::to_string(..)`
  out += ',';
  out += std::to_string(run % s.states);
  out += m.failure == analysis::Failure::none ? ",ok," : ",failed,";
  out += analysis::to_string(m.failure);
  out += ',';
  put(out, m.failure_time);
  out += ',';
  out += analysis::to_string(m.gait);
  analysis::RunMeasures copy = m;
  for (int i = 0; i < int(std::size(kMeasures)); ++i) {
    out += ',';
    put(out, *measure_field(copy, i));
  }
  out += ',';
  out += std::to_string(m.steps);
  out += ',';
  out += std::to_string(m.strokes);
  out += '\n';
}

std::vector<analysis::RunMeasures> read_results(const std::string& path, const SweepSpec& s) {
  std::vector<analysis::RunMeasures> rows;
  std::ifstream in(path);
  if (!in) return rows;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t last = text.rfind('\n');
  if (last == std::string::npos) return rows;
  text.resize(last + 1);  // a row cut by a kill is dropped
  std::stringstream ss(text);
  std::string line;
  std::getline(ss, line);
  if (line + "\n" != results_header(s)) throw ConfigError("--resume: " + path + " belongs to a different sweep (header differs)");
  const std::size_t lead = 2 + s.axes.size() + 1;  // run, cell, axes, state
  while (std::getline(ss, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) c.push_back(x);
    if (c.size() != lead + 4 + std::size(kMeasures) + 2)
      throw ConfigError("--resume: " + path + ": row " + std::to_string(rows.size() + 1) + " has " + std::to_string(c.size()) + " columns");
    if (std::stoll(c[0]) != std::int64_t(rows.size()))
      throw ConfigError("--resume: " + path + ": runs out of order at row " + std::to_string(rows.size() + 1));
    analysis::RunMeasures m;
    using analysis::Failure;
    using analysis::Gait;
    m.failure = parse_enum(c[lead + 1], {Failure::none, Failure::nonfinite, Failure::touch, Failure::stall, Failure::tilt}, "failure");
    m.failure_time = std::stod(c[lead + 2]);
    m.gait = parse_enum(c[lead + 3], {Gait::unstable, Gait::crawl, Gait::bounce}, "gait");
    for (int i = 0; i < int(std::size(kMeasures)); ++i) *measure_field(m, i) = std::stod(c[lead + 4 + std::size_t(i)]);
    m.steps = std::stoi(c[lead + 4 + std::size(kMeasures)]);
    m.strokes = std::stoi(c[lead + 5 + std::size(kMeasures)]);
    rows.push_back(m);
  }
  return rows;
}

std::string cells_header(const SweepSpec& s) {
  std::string h = "cell";
  for (const Axis& a : s.axes) h += "," + a.name;
  h += ",runs,fail_fraction,crawl_fraction,bounce_fraction,p_mean,p_std,speed_mean,speed_std,cost_mean,cot_mean\n";
  return h;
}

void append_cell(std::string& out, const SweepSpec& s, std::int64_t cell, const analysis::CellStats& c) {
  out += std::to_string(cell);
  for (double x : s.coords(cell)) {
    out += ',';
    put(out, x);
  }
  out += ',';
  out += std::to_string(c.runs);
  for (double v : {c.fail_fraction, c.crawl_fraction, c.bounce_fraction, c.p_mean, c.p_std, c.speed_mean,
                   c.speed_std, c.cost_mean, c.cot_mean}) {
    out += ',';
    put(out, v);
  }
  out += '\n';
}

}  // namespace podia
