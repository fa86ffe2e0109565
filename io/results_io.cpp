#include "io/results_io.hpp"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "io/io.hpp"

namespace podia {
namespace {

void put(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}
void put(std::string& out, int v) { out += std::to_string(v); }
void put(std::string& out, analysis::Failure f) { out += analysis::to_string(f); }
void put(std::string& out, analysis::Gait g) { out += analysis::to_string(g); }

/// Where a row came from, for the message of a bad cell.
struct Where {
  const std::string& path;
  std::size_t line;
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError("--resume: " + path + ":" + std::to_string(line) + ": " + what);
  }
};

// Each parse takes the whole cell or fails: "1.5x", "" and " 2" are not numbers.
void parse(const std::string& c, double& v, const Where& at, const char* name) {
  char* end = nullptr;
  errno = 0;
  v = c.empty() ? 0.0 : std::strtod(c.c_str(), &end);
  if (c.empty() || end != c.c_str() + c.size() || std::isspace(static_cast<unsigned char>(c[0])))
    at.fail(std::string(name) + " '" + c + "' is not a number");
}
void parse(const std::string& c, std::int64_t& v, const Where& at, const char* name) {
  char* end = nullptr;
  errno = 0;
  v = c.empty() ? 0 : std::strtoll(c.c_str(), &end, 10);
  if (c.empty() || end != c.c_str() + c.size() || errno == ERANGE ||
      std::isspace(static_cast<unsigned char>(c[0])))
    at.fail(std::string(name) + " '" + c + "' is not a whole number");
}
void parse(const std::string& c, int& v, const Where& at, const char* name) {
  std::int64_t w = 0;
  parse(c, w, at, name);
  if (w < std::numeric_limits<int>::min() || w > std::numeric_limits<int>::max())
    at.fail(std::string(name) + " '" + c + "' is out of range");
  v = int(w);
}
template <class E>
void parse_enum(const std::string& c, E& v, std::initializer_list<E> all, const Where& at, const char* name) {
  for (E e : all)
    if (analysis::to_string(e) == c) {
      v = e;
      return;
    }
  at.fail(std::string("unknown ") + name + " '" + c + "'");
}
void parse(const std::string& c, analysis::Failure& v, const Where& at, const char* name) {
  using analysis::Failure;
  parse_enum(c, v, {Failure::none, Failure::nonfinite, Failure::touch, Failure::stall, Failure::tilt}, at,
             name);
}
void parse(const std::string& c, analysis::Gait& v, const Where& at, const char* name) {
  using analysis::Gait;
  parse_enum(c, v, {Gait::unstable, Gait::crawl, Gait::bounce}, at, name);
}

}  // namespace

std::string results_header(const SweepConfig& s) {
  std::string h = "run,cell";
  for (const Axis& a : s.axes) h += "," + a.name;
  h += ",state,status";
#define PODIA_X(type, name, init, meaning) h += "," #name;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  h += '\n';
  return h;
}

void append_result(std::string& out, const SweepConfig& s, std::int64_t run, const analysis::RunMeasures& m) {
  const std::int64_t cell = run / s.states;
  out += std::to_string(run) + "," + std::to_string(cell);
  for (double x : s.coords(cell)) {
    out += ',';
    put(out, x);
  }
  // piecewise appends: GCC 12 warns falsely (-Wrestrict) on `out += "," + std::to_string(..)`
  out += ',';
  out += std::to_string(run % s.states);
  out += m.failure == analysis::Failure::none ? ",ok" : ",failed";
#define PODIA_X(type, name, init, meaning) \
  out += ',';                              \
  put(out, m.name);
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
  out += '\n';
}

std::vector<analysis::RunMeasures> read_results(const std::string& path, const SweepConfig& s) {
  std::vector<analysis::RunMeasures> rows;
  std::string text = io::read_input(path, "the checkpoint", io::kTableBytes);
  const std::size_t last = text.rfind('\n');
  if (last == std::string::npos) return rows;
  text.resize(last + 1);  // the last line, cut by a kill before its newline, is dropped
  std::stringstream ss(text);
  std::string line;
  std::getline(ss, line);
  if (line + "\n" != results_header(s))
    throw ConfigError("--resume: " + path + " belongs to a different sweep (header differs)");
  const std::size_t lead = 2 + s.axes.size() + 2;  // run, cell, axes, state, status
  const std::size_t columns = lead + std::size_t(analysis::run_measure_fields);
  while (std::getline(ss, line)) {
    const Where at{path, rows.size() + 2};  // the header is line 1
    std::vector<std::string> c;
    std::size_t from = 0;
    for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1)
      c.push_back(line.substr(from, comma - from));
    c.push_back(line.substr(from));
    if (c.size() < columns)
      at.fail("partial row: " + std::to_string(c.size()) + " of " + std::to_string(columns) + " columns");
    if (c.size() > columns)
      at.fail(std::to_string(c.size()) + " columns, expected " + std::to_string(columns));
    std::int64_t run = 0;
    parse(c[0], run, at, "run");
    if (run != std::int64_t(rows.size()))
      at.fail("run " + c[0] + " where run " + std::to_string(rows.size()) + " belongs (runs out of order)");
    analysis::RunMeasures m;
    std::size_t k = lead;
#define PODIA_X(type, name, init, meaning) parse(c[k++], m.name, at, #name);
    PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
    rows.push_back(m);
  }
  return rows;
}

std::string cells_header(const SweepConfig& s) {
  std::string h = "cell";
  for (const Axis& a : s.axes) h += "," + a.name;
  h += ",runs,fail_fraction,crawl_fraction,bounce_fraction,p_mean,p_std,speed_mean,speed_std,cost_mean,cot_"
       "mean\n";
  return h;
}

void append_cell(std::string& out, const SweepConfig& s, std::int64_t cell, const analysis::CellStats& c) {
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
