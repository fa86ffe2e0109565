// results.csv (io/results_io.hpp): every field of PODIA_RUN_MEASURES written and read back
// bit for bit, a cut last line dropped, and a strict reader for everything else.
#include "io/results_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ensemble/sweep.hpp"

namespace podia {
namespace {

namespace fs = std::filesystem;
using analysis::RunMeasures;

SweepSpec two_by_two() {
  return parse_sweep(sweep_table("phase-mg-fmax", "",
                                 {"sweep.mg=[1.0,2.0]", "sweep.fmax=[0.4,1.0]", "sweep.initial_states=2"}));
}

RunMeasures sample_measures(int k) {
  RunMeasures m;
  m.failure = k % 2 ? analysis::Failure::tilt : analysis::Failure::none;
  m.failure_time = k % 2 ? 12.5 + k : RunMeasures::nan;
  m.gait = k % 2 ? analysis::Gait::unstable : analysis::Gait::bounce;
  m.x_displacement = 0.1 * k + 1.0 / 3.0;  // needs all 17 digits
  m.mean_speed = -std::ldexp(1.0, -40) * k;
  m.mean_p = k == 2 ? RunMeasures::nan : 0.25 + k;
  m.cost_of_transport = 1e300 * k;
  m.steps = 100 + k;
  m.strokes = 7 * k;
  m.adhesion_detachments = 3 * k;
  m.friction_detachments = k + 1;
  m.x_total = k == 1 ? RunMeasures::nan : 200.0 / 3.0 + k;
  m.capped_steps = 5 * k;
  return m;
}

std::string table(const SweepSpec& s, int rows) {
  std::string text = results_header(s);
  for (int r = 0; r < rows; ++r) append_result(text, s, r, sample_measures(r));
  return text;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("podia_results_io_" + name + ".csv");
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// Bit for bit, every field (the list itself: a measure added to it is compared too).
bool same(double x, double y) { return std::isnan(x) ? std::isnan(y) : x == y; }
template <class V>
bool same(V x, V y) {
  return x == y;
}

void expect_same(const RunMeasures& a, const RunMeasures& b, int row) {
#define PODIA_X(type, name, init, meaning) EXPECT_TRUE(same(a.name, b.name)) << #name << " row " << row;
  PODIA_RUN_MEASURES(PODIA_X)
#undef PODIA_X
}

/// The ConfigError read_results throws for `text`, or "" if it throws none.
std::string error_of(const std::string& name, const std::string& text) {
  const fs::path p = write(name, text);
  try {
    read_results(p.string(), two_by_two());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ResultsIo, HeaderHasOneColumnPerField) {
  const std::string h = results_header(two_by_two());
  EXPECT_EQ(h.rfind("run,cell,mg,fmax,state,status,failure,failure_time,gait,x_displacement,", 0), 0u) << h;
  EXPECT_NE(h.find(",mean_stroke,steps,strokes,push_work,pull_work,pull_fraction,adhesion_detachments,"
                   "friction_detachments,x_total,capped_steps\n"),
            std::string::npos)
      << h;
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), 5 + analysis::run_measure_fields) << h;
}

TEST(ResultsIo, RoundTripsEveryFieldBitForBit) {
  const SweepSpec s = two_by_two();
  const auto back = read_results(write("round", table(s, 5)).string(), s);
  ASSERT_EQ(back.size(), 5u);
  for (int r = 0; r < 5; ++r) expect_same(back[std::size_t(r)], sample_measures(r), r);
}

TEST(ResultsIo, DropsOnlyALastLineCutBeforeItsNewline) {
  const SweepSpec s = two_by_two();
  const std::string whole = table(s, 4);
  const std::string cut = whole.substr(0, whole.size() - 20);  // what a kill mid-write leaves
  EXPECT_EQ(read_results(write("cut", cut).string(), s).size(), 3u);
}

TEST(ResultsIo, RejectsABadRowNamingFileAndLine) {
  const SweepSpec s = two_by_two();
  const std::string head = table(s, 2);  // header (line 1) and rows 0, 1 (lines 2, 3)
  std::string row;
  append_result(row, s, 2, sample_measures(2));
  auto replace_cell = [&](int cell, const std::string& v) {
    std::string r = row;
    std::size_t from = 0;
    for (int c = 0; c < cell; ++c) from = r.find(',', from) + 1;
    const std::size_t to = r.find_first_of(",\n", from);
    return r.replace(from, to - from, v);
  };
  const struct {
    const char* name;
    std::string text;
    const char* says;
  } bad[] = {
      {"partial", head + row.substr(0, row.find(",ok")) + "\n", "partial row"},
      {"extra", head + row.substr(0, row.size() - 1) + ",7\n", "columns, expected"},
      {"blank", head + "\n", "partial row"},
      {"not_number", head + replace_cell(9, "1.5x"), "x_displacement '1.5x' is not a number"},
      {"empty_cell", head + replace_cell(10, ""), "mean_speed '' is not a number"},
      // strokes: before push_work, pull_work, pull_fraction, the two detachment counts, x_total
      // and capped_steps
      {"not_int", head + replace_cell(int(std::count(row.begin(), row.end(), ',')) - 7, "3.5"),
       "strokes '3.5'"},
      {"failure", head + replace_cell(6, "wobble"), "unknown failure 'wobble'"},
      {"run_id", head + replace_cell(0, "5"), "run 5 where run 2 belongs"},
  };
  for (const auto& b : bad) {
    const std::string msg = error_of(b.name, b.text);
    EXPECT_NE(msg.find(b.says), std::string::npos) << b.name << ": " << msg;
    EXPECT_NE(msg.find(std::string("podia_results_io_") + b.name + ".csv:4:"), std::string::npos)
        << b.name << ": " << msg;
  }
  EXPECT_EQ(error_of("good", head + row), "");
}

}  // namespace
}  // namespace podia
