// apps/reproduce_cmd.cpp: `podia reproduce --quick` writes REPORT.md with one row for every
// claim of analysis/claims.hpp (none silently dropped), each with its run count, estimate and
// verdict, on random starts and (the phase planes) on the paper's own start; the Fig. 10c claim
// as the paper states it; the machine and time; the figures it names. Run again into its own folder, it
// replaces its outputs and keeps a user's files. `podia stand`: the standing foot's files and its refusals.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/claims.hpp"

namespace {

namespace fs = std::filesystem;
using podia::analysis::claims;
using podia::analysis::Source;

std::string slurp_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The cells of a table row "| a | b | c |" (cells escape their own pipes as "\\|").
std::vector<std::string> cells_of(std::string row) {
  std::vector<std::string> out;
  if (row.size() < 4) return out;
  row = row.substr(2, row.size() - 4);
  for (std::size_t at = 0;;) {
    const std::size_t next = row.find(" | ", at);
    out.push_back(row.substr(at, next == std::string::npos ? std::string::npos : next - at));
    if (next == std::string::npos) break;
    at = next + 3;
  }
  return out;
}

int run_cmd(const std::string& args) {
  const std::string cmd = "'" + std::string(PODIA_BINARY_DIR) + "/apps/podia' " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReproduceCli, QuickReportHasEveryClaimOfTheTableWithAVerdict) {
  const fs::path dir = fs::temp_directory_path() / ("podia_reproduce_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run_cmd("reproduce --quick --out '" + dir.string() + "'"), 0);
  const std::string report = slurp_file(dir / "REPORT.md");
  // rows: | `id` | where | says | measures | runs | estimate | rule | verdict | paper's start | measured |
  std::map<std::string, std::vector<std::string>> rows;
  std::map<std::string, std::size_t> at;
  std::istringstream lines(report);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("| `", 0) == 0) {
      const auto c = cells_of(l);
      ASSERT_GE(c.size(), 10u) << l;
      const std::string id = c[0].substr(1, c[0].size() - 2);
      EXPECT_EQ(rows.count(id), 0u) << "twice: " << id;
      rows[id] = c;
      at[id] = report.find(l);
    }
  const std::size_t podia_section = report.find("## podia's own expectations");
  ASSERT_NE(podia_section, std::string::npos);
  for (const auto& c : claims()) {
    const std::string id(c.id);
    ASSERT_EQ(rows.count(id), 1u) << "claim " << id << " is missing from REPORT.md";
    const auto& r = rows[id];
    const std::string verdict = r[7];
    EXPECT_TRUE(verdict == "agrees" || verdict == "**differs**" || verdict == "inconclusive" ||
                verdict == "not run")
        << id << ": " << verdict;
    // "not run" only for a claim the table says podia cannot test, and then with its reason
    EXPECT_EQ(verdict == "not run", !c.why_not.empty()) << id << " " << r[9];
    // every phase-plane claim also has a verdict on the paper's protocol (one start a cell), no other claim
    const bool plane = id.rfind("phase_", 0) == 0;
    EXPECT_EQ(r[8] != "-", plane) << id << ": " << r[8];
    if (plane)
      EXPECT_TRUE(r[8].rfind("agrees: ", 0) == 0 || r[8].rfind("**differs**: ", 0) == 0 ||
                  r[8].rfind("inconclusive: ", 0) == 0)
          << id << ": " << r[8];
    if (verdict != "not run") {
      EXPECT_GE(std::stoi(r[4]), 1) << id;                                   // a run count
      EXPECT_NE(r[5].find_first_of("0123456789"), std::string::npos) << id;  // an estimate
    }
    // the paper's claims above podia's own section, podia's below
    EXPECT_EQ(at[id] > podia_section, c.source == Source::podia) << id;
  }
  EXPECT_EQ(rows.size(), claims().size());
  // every verdict is the pinned one (tests/apps/reproduce_quick_verdicts.txt): a verdict that
  // changes fails here until it is reviewed and the table regenerated (the file says how)
  {
    const fs::path pinned_file =
        fs::path(PODIA_SOURCE_DIR) / "tests" / "apps" / "reproduce_quick_verdicts.txt";
    std::map<std::string, std::string> pinned;
    std::string now;  // the table as this build gives it, in the file's format (its comments kept)
    std::istringstream in(slurp_file(pinned_file));
    for (std::string l; std::getline(in, l);) {
      if (l.empty() || l[0] == '#') {
        now += l + "\n";
        continue;
      }
      const std::size_t sp = l.find(' ');
      ASSERT_NE(sp, std::string::npos) << pinned_file << ": " << l;
      pinned[l.substr(0, sp)] = l.substr(sp + 1);
    }
    // "<ensemble verdict>", and " / <paper's-start verdict>" for a phase-plane claim
    auto both = [](const std::vector<std::string>& r) {
      return r[8] == "-" ? r[7] : r[7] + " / " + r[8].substr(0, r[8].find(':'));
    };
    for (const auto& [id, r] : rows) now += id + " " + both(r) + "\n";
    std::map<std::string, std::string> got;
    for (const auto& [id, r] : rows) got[id] = both(r);
    if (got != pinned) {
      const fs::path fresh = fs::path(PODIA_BINARY_DIR) / "tests" / "reproduce_quick_verdicts.txt";
      std::ofstream(fresh) << now;
      for (const auto& [id, v] : got)
        EXPECT_EQ(v, pinned.count(id) ? pinned[id] : "(not pinned)") << "claim " << id;
      for (const auto& [id, v] : pinned) EXPECT_EQ(got.count(id), 1u) << "pinned claim " << id << " is gone";
      ADD_FAILURE() << "the quick study's verdicts changed; this build's table is in " << fresh
                    << ": review it, then copy it over " << pinned_file;
    }
  }
  // the Fig. 10c claim quoted as the paper states it, read row by row on both protocols
  const auto& c10 = rows["phase_gamma_mg.light_bounce_heavy_crawl"];
  EXPECT_NE(c10[2].find("at lower load mg, the sea star bounces but as mg increases"), std::string::npos)
      << c10[2];
  EXPECT_NE(c10[9].find("per gamma row: "), std::string::npos) << c10[9];
  EXPECT_NE(c10[8].find("per gamma row: "), std::string::npos) << c10[8];
  // the paper's protocol: its planes, one run a cell, beside the ensemble's
  for (const char* plane : {"phase-mg-fmax-paper", "phase-gamma-fmax-paper", "phase-gamma-mg-paper"})
    EXPECT_TRUE(fs::exists(dir / plane / "results.csv")) << plane;
  EXPECT_NE(report.find("On the paper's own protocol"), std::string::npos);
  // the spread of single starts' upper slopes, beside the paper start's boundary search
  EXPECT_NE(rows["phase_mg_fmax.upper_slope"][8].find("boundary-mg-fmax-paper/boundary.csv"),
            std::string::npos);
  EXPECT_NE(rows["phase_mg_fmax.upper_slope"][8].find("random starts alone"), std::string::npos);
  // a generalisation of the paper's figure is podia's, not the paper's
  EXPECT_EQ(podia::analysis::find_claim("podia.crawl_typical")->source, Source::podia);
  EXPECT_EQ(report.find("needs enough weight"), std::string::npos);
  // the (mg, F_max) slope claims rest on the boundary search, whose tables are in the folder
  for (const char* id :
       {"phase_mg_fmax.upper_slope", "phase_mg_fmax.lower_rises_light", "phase_mg_fmax.lower_flat_heavy"})
    EXPECT_NE(rows[id][9].find("podia boundary (boundary-mg-fmax/boundary.csv)"), std::string::npos) << id;
  EXPECT_TRUE(fs::exists(dir / "boundary-mg-fmax" / "boundary.csv"));
  EXPECT_TRUE(fs::exists(dir / "boundary-mg-fmax" / "results.csv"));
  // how long and on what
  EXPECT_NE(report.find("The report took "), std::string::npos);
  EXPECT_NE(report.find("hardware threads"), std::string::npos);
  // the movies section names the paper's S1-S9; the quick study makes none
  EXPECT_NE(report.find("## Movies"), std::string::npos);
  EXPECT_NE(report.find("S1-S9"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "runs" / "bounce-ic-noise"));
  // podia's own studies past the paper: their section after the claims, each study in it (tiny
  // in a quick report, which says so), none of them a claim row
  const std::size_t beyond = report.find("## Beyond the paper");
  ASSERT_NE(beyond, std::string::npos);
  EXPECT_GT(beyond, podia_section);
  for (const char* study :
       {"### Push/pull bias on slopes and walls (`incline-bias`)", "### Adhesion on a wall (`adhesion`)",
        "### Rough ground (`rough`)", "### Many feet (`many-feet`)"})
    EXPECT_NE(report.find(study, beyond), std::string::npos) << study;
  EXPECT_NE(report.find("Quick report: each study is a tiny version", beyond), std::string::npos);
  for (const auto& [id, where] : at) EXPECT_LT(where, beyond) << id;
  for (const char* folder : {"incline-bias", "adhesion", "rough", "many-feet-N10", "many-feet-N30"})
    EXPECT_TRUE(fs::exists(dir / folder / "results.csv")) << folder;
  EXPECT_NE(report.find("| 90 | ", beyond), std::string::npos);  // the wall's row of incline-bias
  // the standing foot ran
  EXPECT_TRUE(fs::exists(dir / "runs" / "stand" / "cycles.csv"));
  EXPECT_EQ(rows["stand.extension_slower"][7], "agrees");
#if PODIA_HAVE_RENDER
  // every image the report links to was written
  const std::regex link(R"(\]\(([^)]+\.png)\))");
  int images = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), link); it != std::sregex_iterator();
       ++it) {
    EXPECT_TRUE(fs::exists(dir / (*it)[1].str())) << (*it)[1].str();
    ++images;
  }
  EXPECT_GE(images, 7 + 4 + 3 * 5 + 1);
#endif
  // run again into its own folder: its outputs are replaced, a user's files inside are kept
  // (podia never deletes a folder), and the report is the same but for its time and load
  for (const char* sub : {"phase-mg-fmax", "runs/crawl"})
    std::ofstream(dir / sub / "mine.txt") << "my notes\n";
  ASSERT_EQ(run_cmd("reproduce --quick --out '" + dir.string() + "'"), 0);
  for (const char* sub : {"phase-mg-fmax", "runs/crawl"})
    EXPECT_TRUE(fs::exists(dir / sub / "mine.txt")) << sub;
  EXPECT_TRUE(fs::exists(dir / "phase-mg-fmax" / "results.csv"));
  const std::string again = slurp_file(dir / "REPORT.md");
  auto tables = [](const std::string& r) { return r.substr(r.find("## The paper's claims")); };
  EXPECT_EQ(tables(again), tables(report)) << "the verdicts are deterministic";
  fs::remove_all(dir);
}

// --sensitivity: the quick study again under each open choice, each variant's --set recorded in
// its own folders, and a table that names what flips each claim.
TEST(ReproduceCli, SensitivityTableNamesWhatFlipsEachClaim) {
  const fs::path dir = fs::temp_directory_path() / ("podia_sensitivity_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run_cmd("reproduce --quick --sensitivity --out '" + dir.string() + "'"), 0);
  const std::string report = slurp_file(dir / "REPORT.md");
  const std::size_t at = report.find("## What each verdict rests on");
  ASSERT_NE(at, std::string::npos);
  const std::vector<std::string> variants = {"body-9",    "bounce-p-0.6", "stall-0.1", "beta-max-0.4",
                                             "eps-pi-25", "dt-0.005",     "starts-16", "switch-step"};
  for (const auto& v : variants) {
    EXPECT_NE(report.find("| `" + v + "` |", at), std::string::npos) << v;
    EXPECT_TRUE(fs::exists(dir / "sensitivity" / v / "phase-mg-fmax" / "results.csv")) << v;
  }
  // each variant's change is what its runs recorded
  EXPECT_NE(
      slurp_file(dir / "sensitivity" / "dt-0.005" / "phase-mg-fmax" / "sweep.json").find("\"dt\": 0.005"),
      std::string::npos);
  EXPECT_NE(
      slurp_file(dir / "sensitivity" / "bounce-p-0.6" / "starts" / "sweep.json").find("\"bounce_p\": 0.6"),
      std::string::npos);
  EXPECT_NE(slurp_file(dir / "sensitivity" / "starts-16" / "phase-mg-fmax" / "sweep.json")
                .find("\"states_per_cell\": 16"),
            std::string::npos);
  // one row a measured claim, each ending in what it rests on
  int rows = 0;
  std::istringstream lines(report.substr(at));
  std::string bounce_p_row;
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("| `", 0) != 0 ||
        l.find("| robust") == std::string::npos && l.find("| flipped by") == std::string::npos)
      continue;
    ++rows;
    EXPECT_EQ(cells_of(l).size(), variants.size() + 3) << l;
    if (l.rfind("| `order.bounce_p` |", 0) == 0) bounce_p_row = l;
  }
  int measured = 0;
  for (const auto& c : claims()) measured += c.why_not.empty();
  EXPECT_EQ(rows, measured);
  // a lower bounce threshold admits bounces of lower p: the mean p of the bounces falls below the
  // claim's 0.95
  EXPECT_NE(bounce_p_row.find("flipped by bounce-p-0.6"), std::string::npos) << bounce_p_row;
  fs::remove_all(dir);
}

#if PODIA_HAVE_RENDER
TEST(RenderCli, UnitsOption) {
  const fs::path dir = fs::temp_directory_path() / ("podia_units_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run_cmd("simulate --preset walker2 --set t_end=5 --no-images --out '" + dir.string() + "'"), 0);
  EXPECT_FALSE(fs::exists(dir / "run.png"));
  EXPECT_EQ(run_cmd("render '" + dir.string() + "' --units asterias"), 0);
  EXPECT_TRUE(fs::exists(dir / "run.png"));
  EXPECT_EQ(run_cmd("render '" + dir.string() + "' --units furlongs"), 2);
  // podia simulate --units draws the same figure as podia render --units; model units differ
  const std::string asterias = slurp_file(dir / "run.png");
  ASSERT_EQ(run_cmd("simulate --preset walker2 --set t_end=5 --units asterias --out '" + dir.string() + "'"),
            0);
  EXPECT_TRUE(slurp_file(dir / "run.png") == asterias);
  ASSERT_EQ(run_cmd("simulate --preset walker2 --set t_end=5 --out '" + dir.string() + "'"), 0);
  EXPECT_FALSE(slurp_file(dir / "run.png") == asterias);
  EXPECT_EQ(run_cmd("simulate --preset walker2 --set t_end=5 --units furlongs --out '" + dir.string() + "'"),
            2);
  EXPECT_EQ(run_cmd("reproduce --quick --units furlongs --out '" + (dir / "r").string() + "'"), 2);
  fs::remove_all(dir);
}
#endif

TEST(StandCli, WritesTraceAndCyclesAndRefusesBadInput) {
  const fs::path dir = fs::temp_directory_path() / ("podia_stand_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run_cmd("stand --out '" + dir.string() + "' --t-end 10"), 0);
  const std::string cycles = slurp_file(dir / "cycles.csv");
  EXPECT_EQ(cycles.rfind("cycle,start,extension,contraction\n", 0), 0u) << cycles;
  EXPECT_NE(cycles.find("\n0,0,2.0027"), std::string::npos) << cycles;
  EXPECT_NE(slurp_file(dir / "trace.csv").find("\n0,1,0,push,0\n"), std::string::npos);
  EXPECT_NE(slurp_file(dir / "stand.json").find("\"mu\": 0.15"), std::string::npos);
  fs::remove_all(dir);
  EXPECT_EQ(run_cmd("stand --out '" + dir.string() + "' --mg -1"), 2);
  EXPECT_EQ(run_cmd("stand --out '" + dir.string() + "' --dt 0"), 2);
  fs::remove_all(dir);
}

}  // namespace
