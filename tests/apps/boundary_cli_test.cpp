// apps/boundary_cmd.cpp: `podia boundary` end to end, run as a child process: the tables of a
// small one-axis search, its results rows equal to the grid sweep's at the same points, --resume
// after a kill, and bad documents (exit 2, one line naming the key).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/apps/support.hpp"

namespace {

namespace fs = std::filesystem;

using podia::test::podia_bin;
using podia::test::run_podia;
using podia::test::slurp;
// the crawl case at t = 8 (windows inside it), F_max 0.2..3.2 scanned in 4, to 0.1, 4 starts
const std::string windows =
    "--set model.t_end=8 --set measure.metric_from=6 --set measure.metric_to=8 "
    "--set measure.spectrum_from=4 --set measure.spectrum_to=8 --set measure.stroke_from=4 "
    "--set measure.stroke_to=8 --set sweep.initial_states=4 --quiet --no-images ";
const std::string small =
    "--preset boundary-fmax --set 'sweep.fmax={from=0.2,to=3.2,steps=4}' "
    "--set boundary.resolution=0.1 " +
    windows;

/// A fresh scratch folder for one test of this file (tests/apps/support.hpp).
struct Scratch : podia::test::Scratch {
  explicit Scratch(const std::string& name) : podia::test::Scratch("boundary_cli", name) {}
};

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

/// `podia boundary ARGS` into `out`, killed after `seconds` (anywhere: before, inside or after
/// the rounds), then resumed; the resume's exit code.
int kill_and_resume(const std::string& args, const fs::path& out, const fs::path& err, const char* seconds) {
  const std::string cmd = std::string("timeout -s KILL ") + seconds + " '" + podia_bin + "' boundary " +
                          args + " --threads 1 --out '" + out.string() + "' >/dev/null 2>&1";
  (void)std::system(cmd.c_str());
  return run_podia("boundary " + args + " --resume --out '" + out.string() + "'", err);
}

TEST(BoundaryCli, WritesItsTablesAndItsRowsAreTheGridSweeps) {
  Scratch s("tables");
  const fs::path a = s.root / "a";
  ASSERT_EQ(run_podia("boundary " + small + " --threads 2 --out '" + a.string() + "'", s.root / "err"), 0)
      << slurp(s.root / "err");
  for (const char* f : {"boundary.csv", "results.csv", "probes.csv", "boundary.json"})
    EXPECT_TRUE(fs::exists(a / f)) << f;
  EXPECT_FALSE(fs::exists(a / ".results.csv.partial"));
  const auto j = nlohmann::json::parse(slurp(a / "boundary.json"));
  EXPECT_EQ(j["boundary"]["measure"], "limits");
  EXPECT_EQ(j["grid_runs"], 31 * 4);
  EXPECT_LT(j["probe_runs"].get<int>(), 31 * 4);
  EXPECT_TRUE(j.contains("rule") && j.contains("seed") && j.contains("podia_version"));
  const auto b = lines(slurp(a / "boundary.csv"));
  ASSERT_GE(b.size(), 3u);  // the header, and a row for each statistic at least
  EXPECT_EQ(b[0], "kind,estimate,interval_lo,interval_hi,bracket_lo,bracket_hi,probes,runs,note");
  // the same search on 1 thread and chunks of 3: the same bytes
  const fs::path c = s.root / "c";
  ASSERT_EQ(
      run_podia("boundary " + small + " --threads 1 --chunk 3 --out '" + c.string() + "'", s.root / "err"),
      0);
  EXPECT_EQ(slurp(a / "results.csv"), slurp(c / "results.csv"));
  EXPECT_EQ(slurp(a / "boundary.csv"), slurp(c / "boundary.csv"));
  // every probe row is the grid sweep's row of the same run number
  const fs::path g = s.root / "g";
  ASSERT_EQ(
      run_podia(
          "sweep --preset phase-mg-fmax --set 'sweep.mg=[1.5]' --set 'sweep.fmax={from=0.2,to=3.2,steps=31}' "
          "--set model.gamma=50 " +
              windows + " --out '" + g.string() + "'",
          s.root / "err"),
      0)
      << slurp(s.root / "err");
  std::map<std::string, std::string> grid;  // run -> the row after run,cell,mg
  for (const auto& l : lines(slurp(g / "results.csv"))) {
    const auto c1 = l.find(','), c2 = l.find(',', c1 + 1), c3 = l.find(',', c2 + 1);
    grid[l.substr(0, c1)] = l.substr(c1 + 1, c2 - c1) + l.substr(c3 + 1);  // cell, then from fmax on
  }
  const auto rows = lines(slurp(a / "results.csv"));
  ASSERT_GT(rows.size(), 5u);
  EXPECT_EQ(rows[0].substr(0, 14), "run,cell,fmax,");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto c1 = rows[i].find(',');
    ASSERT_TRUE(grid.count(rows[i].substr(0, c1))) << rows[i];
    EXPECT_EQ(rows[i].substr(c1 + 1), grid[rows[i].substr(0, c1)]) << "run " << rows[i].substr(0, c1);
  }
}

TEST(BoundaryCli, ResumesAfterAKillToTheSameBytes) {
  Scratch s("resume");
  const fs::path a = s.root / "a", b = s.root / "b";
  ASSERT_EQ(run_podia("boundary " + small + " --out '" + a.string() + "'", s.root / "err"), 0);
  ASSERT_EQ(kill_and_resume(small, b, s.root / "err", "0.3"), 0) << slurp(s.root / "err");
  EXPECT_EQ(slurp(a / "results.csv"), slurp(b / "results.csv"));
  EXPECT_EQ(slurp(a / "boundary.csv"), slurp(b / "boundary.csv"));
  // a different search in that folder is refused, naming what differs
  EXPECT_EQ(
      run_podia("boundary " + small + " --set boundary.resolution=0.2 --resume --out '" + b.string() + "'",
                s.root / "err"),
      2);
  // as a sweep's refusal: the key, and both its values
  EXPECT_NE(slurp(s.root / "err").find("boundary.resolution: was 0.1, now 0.2"), std::string::npos)
      << slurp(s.root / "err");
  // the podia version is part of what a search is: the identity records it, and a folder that
  // another version wrote is refused, naming it
  nlohmann::json identity = nlohmann::json::parse(slurp(b / ".podia-boundary.json"));
  ASSERT_TRUE(identity.contains("podia_version") && identity["podia_version"].is_string())
      << "the identity must record the version: " << identity.dump();
  identity["podia_version"] = identity["podia_version"].get<std::string>() + "-older";
  std::ofstream(b / ".podia-boundary.json") << identity.dump(2) << "\n";
  EXPECT_EQ(run_podia("boundary " + small + " --resume --out '" + b.string() + "'", s.root / "err"), 2);
  EXPECT_NE(slurp(s.root / "err").find("podia_version"), std::string::npos) << slurp(s.root / "err");
  EXPECT_EQ(slurp(b / "results.csv"), slurp(a / "results.csv"));
  // and without --resume, a finished search is not overwritten
  EXPECT_EQ(run_podia("boundary " + small + " --out '" + b.string() + "'", s.root / "err"), 2);
}

TEST(BoundaryCli, MoreStartsAreTheRowsOfAGridOfThatManyAndResumeToTheSameBytes) {
  // With max_starts = 16 a probe's runs are numbered as a 16-start grid's: every row of the
  // search is that grid sweep's row of the same run number, bit for bit; a kill and --resume
  // give the same bytes.
  Scratch s("more");
  const std::string more = small + " --set boundary.max_starts=16";
  const fs::path a = s.root / "a", b = s.root / "b", g = s.root / "g";
  ASSERT_EQ(run_podia("boundary " + more + " --out '" + a.string() + "'", s.root / "err"), 0)
      << slurp(s.root / "err");
  const auto j = nlohmann::json::parse(slurp(a / "boundary.json"));
  EXPECT_EQ(j["grid_runs"], 31 * 4);  // measured against the grid of the document's 4 starts
  EXPECT_EQ(j["boundary"]["max_starts"], 16);
  ASSERT_EQ(run_podia("sweep --preset phase-mg-fmax --set 'sweep.mg=[1.5]' --set "
                      "'sweep.fmax={from=0.2,to=3.2,steps=31}' --set model.gamma=50 " +
                          windows + " --set sweep.initial_states=16 --out '" + g.string() + "'",
                      s.root / "err"),
            0)
      << slurp(s.root / "err");
  std::map<std::string, std::string> grid;
  for (const auto& l : lines(slurp(g / "results.csv"))) {
    const auto c1 = l.find(','), c2 = l.find(',', c1 + 1), c3 = l.find(',', c2 + 1);
    grid[l.substr(0, c1)] = l.substr(c1 + 1, c2 - c1) + l.substr(c3 + 1);
  }
  const auto rows = lines(slurp(a / "results.csv"));
  int beyond = 0;  // rows of starts 4..15: the extra starts
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto c1 = rows[i].find(',');
    const std::string run = rows[i].substr(0, c1);
    ASSERT_TRUE(grid.count(run)) << rows[i];
    EXPECT_EQ(rows[i].substr(c1 + 1), grid[run]) << "run " << run;
    beyond += std::stoll(run) % 16 >= 4;
  }
  EXPECT_GT(beyond, 0);
  ASSERT_EQ(kill_and_resume(more, b, s.root / "err", "0.4"), 0) << slurp(s.root / "err");
  EXPECT_EQ(slurp(a / "results.csv"), slurp(b / "results.csv"));
  EXPECT_EQ(slurp(a / "boundary.csv"), slurp(b / "boundary.csv"));
}

void expect_refused(const std::string& sets, const std::string& names) {
  Scratch s("bad");
  const fs::path out = s.root / "out";
  EXPECT_EQ(run_podia("boundary " + small + sets + " --out '" + out.string() + "'", s.root / "err"), 2)
      << sets;
  const std::string err = slurp(s.root / "err");
  EXPECT_NE(err.find(names), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST(BoundaryCli, BadDocumentsAreOneLineErrorsWithExit2) {
  expect_refused("--set boundary.level=1.5", "boundary.level");
  expect_refused("--set 'sweep.fmax=[0.5,1.0]'", "sweep.fmax");
  expect_refused("--set 'sweep.seed={from=0,to=9,steps=3}' --set 'sweep.order=[\"seed\"]'", "sweep");
  expect_refused("--set boundary.measure=\"mean_p\" --set boundary.level=7", "no crossing");  // none in range
}

/// Every name under `dir` with its bytes (a folder: "dir").
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    m[fs::relative(e.path(), dir).string()] = e.is_directory() ? "dir" : slurp(e.path());
  return m;
}

// A search that finds no crossing is refused (exit 2) after its runs, and leaves the folder as
// it was: no folder where there was none, an existing one with only what it held, and a
// checkpoint --resume found back byte for byte (docs/failure.md).
TEST(BoundaryCli, ASearchThatFindsNothingLeavesTheFolderAsItWas) {
  Scratch s("nothing");
  const std::string none = small + "--set boundary.measure=\"mean_p\" --set boundary.level=7 ";
  const fs::path fresh = s.root / "fresh";
  EXPECT_EQ(run_podia("boundary " + none + "--out '" + fresh.string() + "'", s.root / "err"), 2);
  EXPECT_NE(slurp(s.root / "err").find("no crossing"), std::string::npos) << slurp(s.root / "err");
  EXPECT_FALSE(fs::exists(fresh)) << "a refused search left the folder it made";

  const fs::path held = s.root / "held";
  fs::create_directories(held / "sub");
  std::ofstream(held / "notes.txt") << "mine\n";
  const auto before = contents(held);
  EXPECT_EQ(run_podia("boundary " + none + "--out '" + held.string() + "'", s.root / "err"), 2);
  EXPECT_EQ(contents(held), before);

  // a checkpoint of this very search, left by a SIGTERM mid-scan (--chunk 1: a row at a time;
  // the term comes once a row is in): --resume integrates the rest, finds nothing, and puts the
  // checkpoint back byte for byte, the identity beside it
  const fs::path part = s.root / "part";
  const std::string slow = none + "--set sweep.initial_states=32 --set model.t_end=50 --threads 1 --chunk 1 ";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd =
        "exec '" + podia_bin + "' boundary " + slow + "--out '" + part.string() + "' 2>/dev/null";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 60000; ++i) {  // until the checkpoint holds a row (or the search ended)
    const std::string p = slurp(part / ".results.csv.partial");
    if (std::count(p.begin(), p.end(), '\n') >= 2 || ::waitpid(pid, nullptr, WNOHANG) == pid) break;
    ::usleep(1000);
  }
  ::kill(pid, SIGTERM);
  ::waitpid(pid, nullptr, 0);
  ASSERT_TRUE(fs::exists(part / ".podia-boundary.json")) << "the search ended before the term";
  const auto left = contents(part);
  ASSERT_TRUE(left.count(".results.csv.partial"));
  EXPECT_EQ(run_podia("boundary " + slow + "--resume --out '" + part.string() + "'", s.root / "err"), 2)
      << slurp(s.root / "err");
  EXPECT_NE(slurp(s.root / "err").find("no crossing"), std::string::npos) << slurp(s.root / "err");
  EXPECT_EQ(contents(part), left);
}

}  // namespace
