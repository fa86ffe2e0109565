// apps/sweep_cmd.cpp: `podia sweep` end to end, run as a child process: the three tables,
// resume after a cut checkpoint, determinism across --threads and --chunk, and bad sweep files
// (exit 2, one line naming the field, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "tests/apps/support.hpp"

namespace {

namespace fs = std::filesystem;

using podia::test::podia_bin;
using podia::test::run_podia;
using podia::test::slurp;
// A small (mg, F_max) plane: 3 x 4 cells x 3 starts, t = 40 with windows inside it.
const std::string small =
    "--preset phase-mg-fmax --set 'sweep.mg={from=0.75,to=2.25,steps=3}' --set "
    "'sweep.fmax=[0.3,1.0,1.35,3.0]' "
    "--set sweep.initial_states=3 --set model.t_end=40 --set measure.metric_from=30 --set "
    "measure.metric_to=40 "
    "--set measure.spectrum_from=20 --set measure.spectrum_to=40 --set measure.stroke_from=20 "
    "--set measure.stroke_to=40 --no-images --quiet";

/// A fresh scratch folder for one test of this file (tests/apps/support.hpp).
struct Scratch : podia::test::Scratch {
  explicit Scratch(const std::string& name) : podia::test::Scratch("sweep_cli", name) {}
};

TEST(SweepCli, WritesTablesAndIsIdenticalForAnyThreadsAndChunk) {
  Scratch s("tables");
  ASSERT_EQ(
      run_podia("sweep " + small + " --threads 1 --out '" + (s.root / "a").string() + "'", s.root / "err"), 0)
      << slurp(s.root / "err");
  ASSERT_EQ(run_podia("sweep " + small + " --threads 2 --chunk 5 --out '" + (s.root / "b").string() + "'",
                      s.root / "err"),
            0);
  const std::string a = slurp(s.root / "a" / "results.csv");
  EXPECT_EQ(a, slurp(s.root / "b" / "results.csv"));
  EXPECT_EQ(slurp(s.root / "a" / "cells.csv"), slurp(s.root / "b" / "cells.csv"));
  // 36 runs and a header; the swept keys named after themselves
  std::istringstream in(a);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("run,cell,mg,fmax,state,status,failure,failure_time,gait,", 0), 0u) << header;
  int rows = 0;
  for (std::string l; std::getline(in, l);) ++rows;
  EXPECT_EQ(rows, 36);
  const auto j = nlohmann::json::parse(slurp(s.root / "a" / "sweep.json"));
  EXPECT_EQ(j["runs"], 36);
  EXPECT_EQ(j["axes"][0]["name"], "mg");
  EXPECT_TRUE(j.contains("rule") && j.contains("measure") && j.contains("podia_version") &&
              j.contains("seed"));
  EXPECT_TRUE(j.contains("limits"));
  EXPECT_FALSE(fs::exists(s.root / "a" / ".results.csv.partial"));
  // the folder holds the tables and the sweep's identity, and no lock or temporary
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(s.root / "a")) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{".podia-sweep.json", "cells.csv", "results.csv", "sweep.json"}));
  // cells.csv is the cells of this results.csv (not only the same in two sweeps): each cell's
  // run count, failure and bounce fractions and mean p over stable runs, recomputed here
  const auto table = [](const std::string& text) {
    std::vector<std::map<std::string, std::string>> rows;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> head;
    for (std::stringstream h(line); std::getline(h, line, ',');) head.push_back(line);
    while (std::getline(in, line)) {
      std::map<std::string, std::string> r;
      std::size_t i = 0;
      for (std::stringstream c(line); std::getline(c, line, ',') && i < head.size();) r[head[i++]] = line;
      rows.push_back(r);
    }
    return rows;
  };
  const auto results = table(a), cells = table(slurp(s.root / "a" / "cells.csv"));
  ASSERT_EQ(cells.size(), 12u);
  int failed_runs = 0, bounces = 0;
  for (const auto& c : cells) {
    int runs = 0, failed = 0, bounce = 0, stable = 0;
    double p_sum = 0;
    for (const auto& r : results) {
      if (r.at("cell") != c.at("cell")) continue;
      EXPECT_EQ(r.at("mg"), c.at("mg"));
      EXPECT_EQ(r.at("fmax"), c.at("fmax"));
      ++runs;
      failed += r.at("status") == "failed";
      bounce += r.at("gait") == "bounce";
      if (r.at("status") == "ok") ++stable, p_sum += std::stod(r.at("mean_p"));
    }
    SCOPED_TRACE("cell " + c.at("cell"));
    EXPECT_EQ(runs, 3);
    EXPECT_EQ(std::stoi(c.at("runs")), runs);
    EXPECT_NEAR(std::stod(c.at("fail_fraction")), double(failed) / runs, 1e-12);
    EXPECT_NEAR(std::stod(c.at("bounce_fraction")), double(bounce) / runs, 1e-12);
    if (stable > 0) {
      EXPECT_NEAR(std::stod(c.at("p_mean")), p_sum / stable, 1e-12);
    }
    failed_runs += failed, bounces += bounce;
  }
  EXPECT_GT(failed_runs, 0);  // the plane holds failures and bounces, so the fractions are tested
  EXPECT_GT(bounces, 0);
}

TEST(SweepCli, TheTimeEstimateWeighsTheFeet) {
  // A dry run prints the estimate: 4 runs x 1e4 steps at 1e7 ten-foot steps a second, times a
  // step's cost in ten-foot steps (api/driver.hpp step_cost): 1 at N = 10 (0.004 s), and
  // (1000 / 10) (1 + 990 / 6) = 16600 at N = 1000 (66.4 s; the run takes about 96 CPU-s).
  Scratch s("estimate");
  const std::string many = "sweep --preset many-feet --dry-run --out '" + (s.root / "o").string() + "'";
  ASSERT_EQ(run_podia(many, s.root / "ten", s.root / "err"), 0) << slurp(s.root / "err");
  ASSERT_EQ(run_podia(many + " --set feet=1000 --set spacing=0.01 --set kp=0.01", s.root / "thousand",
                      s.root / "err"),
            0)
      << slurp(s.root / "err");
  EXPECT_NE(slurp(s.root / "ten").find("4e+04 integrator steps (about 0.004 s on one core)"),
            std::string::npos)
      << slurp(s.root / "ten");
  EXPECT_NE(slurp(s.root / "thousand").find("4e+04 integrator steps (about 66.4 s on one core)"),
            std::string::npos)
      << slurp(s.root / "thousand");
  EXPECT_FALSE(fs::exists(s.root / "o"));
}

TEST(SweepCli, ResumeAfterACutCheckpointGivesTheSameResults) {
  Scratch s("resume");
  const fs::path full = s.root / "full", cut = s.root / "cut";
  ASSERT_EQ(run_podia("sweep " + small + " --out '" + full.string() + "'", s.root / "err"), 0);
  const std::string whole = slurp(full / "results.csv");
  // a sweep killed mid-write: 40% of the bytes, the last row cut in half
  fs::create_directories(cut);
  {
    std::ofstream p(cut / ".results.csv.partial");
    p << whole.substr(0, whole.size() * 2 / 5);
  }
  // what the sweep is, recorded when it started (--resume checks it)
  fs::copy_file(full / ".podia-sweep.json", cut / ".podia-sweep.json");
  ASSERT_EQ(run_podia("sweep " + small + " --resume --out '" + cut.string() + "'", s.root / "err"), 0)
      << slurp(s.root / "err");
  EXPECT_EQ(slurp(cut / "results.csv"), whole);
  EXPECT_EQ(slurp(cut / "cells.csv"), slurp(full / "cells.csv"));
  const auto j = nlohmann::json::parse(slurp(cut / "sweep.json"));
  EXPECT_GT(j["resumed_runs"].get<int>(), 5);
  // a second sweep into a finished folder is refused without --resume
  EXPECT_EQ(run_podia("sweep " + small + " --out '" + full.string() + "'", s.root / "err"), 2);
}

TEST(SweepCli, ResumeIsRefusedForAFolderAnotherPodiaVersionWrote) {
  // The version is part of what a sweep is (an older podia may integrate differently): the
  // identity records it, and a folder whose recorded version is not this podia's is refused.
  Scratch s("version");
  const fs::path dir = s.root / "out";
  const std::string one =
      "--preset phase-mg-fmax --set 'sweep.mg=[1.0]' --set 'sweep.fmax=[0.8]' --set sweep.initial_states=2 "
      "--set model.t_end=4 --set measure.metric_from=3 --set measure.metric_to=4 --set "
      "measure.spectrum_from=2 "
      "--set measure.spectrum_to=4 --set measure.stroke_from=2 --set measure.stroke_to=4 --no-images --quiet";
  ASSERT_EQ(run_podia("sweep " + one + " --out '" + dir.string() + "'", s.root / "err"), 0)
      << slurp(s.root / "err");
  const std::string version = nlohmann::json::parse(slurp(dir / "sweep.json"))["podia_version"];
  ASSERT_FALSE(version.empty());
  nlohmann::json identity = nlohmann::json::parse(slurp(dir / ".podia-sweep.json"));
  ASSERT_EQ(identity.value("podia_version", ""), version) << "the identity must record the version";
  // the same folder resumes (nothing left to run) while the version is this podia's
  ASSERT_EQ(run_podia("sweep " + one + " --resume --out '" + dir.string() + "'", s.root / "err"), 0)
      << slurp(s.root / "err");
  identity["podia_version"] = version + "-older";
  std::ofstream(dir / ".podia-sweep.json") << identity.dump(2) << "\n";
  const std::string before = slurp(dir / "results.csv");
  EXPECT_EQ(run_podia("sweep " + one + " --resume --out '" + dir.string() + "'", s.root / "err"), 2);
  const std::string err = slurp(s.root / "err");
  EXPECT_NE(err.find("podia_version"), std::string::npos) << err;
  EXPECT_NE(err.find(version + "-older"), std::string::npos) << "gives the recorded version: " << err;
  EXPECT_EQ(slurp(dir / "results.csv"), before);
}

struct BadSweep {
  const char* name;
  std::string args;
  const char* names;  // the field the message must name
};

class SweepCliBad : public ::testing::TestWithParam<BadSweep> {};

TEST_P(SweepCliBad, ExitsTwoNamesTheFieldWritesNothing) {
  Scratch s(GetParam().name);
  // a states file with a row of the wrong width, for the CSV case
  {
    std::ofstream f(s.root / "states.csv");
    f << "theta_0,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9\n"
      << "0,0.1,0.2,0.3,0.4,0.5,-0.1,-0.2,-0.3,-0.4\n0.1,0.2\n";
  }
  {
    std::ofstream f(s.root / "bad.toml");
    f << "[model]\npreset = \"crawl\"\n[sweep]\nmg = {from = 1, to = 2 steps = 3}\n";  // missing comma
  }
  const fs::path dir = s.root / "out";
  std::string args = GetParam().args;
  for (std::string key : {"STATES", "BADTOML"}) {
    const auto at = args.find(key);
    if (at != std::string::npos)
      args.replace(at, key.size(), (s.root / (key == "STATES" ? "states.csv" : "bad.toml")).string());
  }
  const int rc =
      run_podia("sweep " + args + " --quiet --no-images --out '" + dir.string() + "'", s.root / "err");
  EXPECT_EQ(rc, 2);
  const std::string err = slurp(s.root / "err");
  EXPECT_NE(err.find(GetParam().names), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir)) << "nothing may be written";
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, SweepCliBad,
    ::testing::Values(
        BadSweep{"unknown_axis", "--preset phase-mg-fmax --set sweep.bogus=[1,2]", "sweep.bogus"},
        BadSweep{"empty_axis", "--preset phase-mg-fmax --set sweep.mg=[]", "sweep.mg"},
        BadSweep{"steps_zero", "--preset phase-mg-fmax --set 'sweep.fmax={from=1,to=2,steps=0}'",
                 "sweep.fmax.steps"},
        BadSweep{"window", "--preset phase-mg-fmax --set measure.metric_to=150", "measure.metric"},
        BadSweep{"negative_dt", "--preset phase-mg-fmax --set model.dt=-0.01", "model.dt"},
        BadSweep{"unknown_rule", "--preset robust-ic --set rule.speed=1", "rule.speed"},
        BadSweep{"csv_columns", "--preset phase-mg-fmax --set sweep.initial_states_file='\"STATES\"'",
                 "2 columns, the header has 10"},
        BadSweep{"malformed_toml", "BADTOML", "bad.toml"},
        BadSweep{"unknown_preset", "--preset nope", "--preset"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
