// apps/converge_cmd.cpp: `podia converge` end to end, run as a child process: the outputs of a
// short ladder (one table row per dt, finite orders), and bad input refused with exit 2 and one
// line, before anything is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/support.hpp"

namespace {

namespace fs = std::filesystem;

using podia::test::run_podia;
using podia::test::slurp;

struct Scratch : podia::test::Scratch {
  explicit Scratch(const std::string& name) : podia::test::Scratch("converge_cli", name) {}
};

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(ConvergeCli, WritesOneRowPerDtWithFiniteOrders) {
  Scratch s("ladder");
  const fs::path out = s.root / "out";
  // walker2 to t = 5, sampled every 0.05: dt = 0.04 and 0.02 do not divide it (dense output)
  ASSERT_EQ(run_podia("converge --preset walker2 --set t_end=5 --dts 0.04,0.02,0.01 --tol 1e-3 --out '" +
                          out.string() + "'",
                      s.root / "stdout", s.root / "stderr"),
            0)
      << slurp(s.root / "stderr");
  for (const char* f : {"convergence.csv", "convergence.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
#if PODIA_HAVE_RENDER
  EXPECT_TRUE(fs::exists(out / "convergence.png"));
#endif
  const auto rows = csv_rows(slurp(out / "convergence.csv"));
  ASSERT_EQ(rows.size(), 4u);  // header + one per dt
  EXPECT_EQ(rows[0][0], "dt");
  EXPECT_EQ(rows[0][5], "order");
  const std::vector<double> dts = {0.04, 0.02, 0.01};
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size());
    EXPECT_EQ(std::stod(rows[i][0]), dts[i - 1]);
    EXPECT_EQ(rows[i][2], "100");  // samples t = 0.05 .. 5, the same times at every dt
    const double ex = std::stod(rows[i][3]), ey = std::stod(rows[i][4]);
    EXPECT_TRUE(std::isfinite(ex) && ex > 0) << rows[i][3];
    EXPECT_TRUE(std::isfinite(ey) && ey > 0) << rows[i][4];
    if (i > 1) {
      EXPECT_TRUE(std::isfinite(std::stod(rows[i][5]))) << "order " << rows[i][5];
    }
  }
  // the errors shrink as dt does
  EXPECT_LT(std::stod(rows[3][3]), std::stod(rows[1][3]));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "convergence.json"));
  EXPECT_EQ(j["reference_dt"].get<double>(), 0.01 / 4);
  EXPECT_TRUE(j["order"].is_number());
  EXPECT_GT(j["order"].get<double>(), 0.5);
  EXPECT_TRUE(j["dt_for_tol"].is_number());
  const std::string printed = slurp(s.root / "stdout");
  EXPECT_NE(printed.find("least-squares order"), std::string::npos) << printed;
}

TEST(ConvergeCli, BadInputIsRefusedWithOneLine) {
  Scratch s("bad");
  const fs::path out = s.root / "out";
  for (const std::string& bad :
       {std::string("--preset walker2 --dts ''"), std::string("--preset walker2 --dts 0.02,-0.01"),
        std::string("--preset walker2 --dts 0.02,0"), std::string("--preset walker2 --dts 0.02,x"),
        std::string("--preset walker2 --dts 0.02"), std::string("--preset walker2 --dts 0.02,0.02"),
        std::string("--preset walker2 --dts 0.02,nan"), std::string("--preset nowhere"),
        std::string("--preset walker2 --tol=-1")}) {
    const fs::path err = s.root / "stderr";
    EXPECT_EQ(run_podia("converge " + bad + " --out '" + out.string() + "'", err), 2) << bad;
    const std::string msg = slurp(err);
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << bad << ": " << msg;
    EXPECT_NE(msg.find("error"), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out / "convergence.csv")) << bad;
  }
}

// Refused before any run, not after the ladder: a folder that holds a run or a sweep, and a
// reference run that stops before its first sample (there is nothing to compare, and every
// error would read 0). Either leaves the folder as it was.
TEST(ConvergeCli, RefusalsLeaveTheFolderAsItWas) {
  Scratch s("refused");
  const fs::path run = s.root / "run", err = s.root / "stderr";
  ASSERT_EQ(
      run_podia("simulate --preset walker2 --set t_end=1 --no-images --out '" + run.string() + "'", err), 0);
  const std::string traj = slurp(run / "trajectory.csv");
  EXPECT_EQ(
      run_podia("converge --preset walker2 --set t_end=1 --out '" + run.string() + "'", "/dev/null", err), 2);
  EXPECT_NE(slurp(err).find("holds a podia sweep or run"), std::string::npos) << slurp(err);
  EXPECT_EQ(slurp(run / "trajectory.csv"), traj);
  EXPECT_FALSE(fs::exists(run / "convergence.csv"));

  // F_max = 1e9 throws the walker into the ground at once: the reference has no sample past t = 0
  const fs::path out = s.root / "out";
  const fs::path sout = s.root / "stdout";
  EXPECT_EQ(run_podia("converge --preset walker2 --set t_end=1 --set fmax=1e9 --no-images --out '" +
                          out.string() + "'",
                      sout, err),
            2);
  const std::string msg = slurp(err);
  EXPECT_NE(msg.find("before its first sample"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_EQ(slurp(sout), "") << "the refused ladder printed a table";
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
