// apps/podia.cpp: `podia simulate` end to end, run as a child process. Good input writes
// trajectory.csv, events.csv and run.json; bad input exits with code 2, one stderr line naming
// the key, and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "presets/presets.hpp"
#include "tests/apps/support.hpp"

namespace {

namespace fs = std::filesystem;

using podia::test::podia_bin;
using podia::test::run_podia;
using podia::test::slurp;

/// A fresh scratch folder for one test of this file (tests/apps/support.hpp).
struct Scratch : podia::test::Scratch {
  explicit Scratch(const std::string& name) : podia::test::Scratch("cli_test", name) {}
};

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, c);) out.push_back(f);
  return out;
}

/// stdout of a shell command (empty when it fails).
std::string shell_out(const std::string& cmd) {
  std::string text;
  if (FILE* pipe = ::popen((cmd + " 2>/dev/null").c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, pipe)) text += buf;
    if (::pclose(pipe) != 0) text.clear();
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

TEST(Cli, VersionNamesTheCommitTheBinaryWasBuiltFrom) {
  // Stamped at build time (cmake/podia_version.cmake), so a rebuild after a commit names it.
  const std::string rev = shell_out("git -C '" + std::string(PODIA_SOURCE_DIR) + "' rev-parse --short HEAD");
  if (rev.empty()) GTEST_SKIP() << "not a git checkout";
  Scratch s("version");
  ASSERT_EQ(run_podia("--version", s.root / "out.txt", s.root / "err.txt"), 0);
  std::ifstream in(s.root / "out.txt");
  std::string version;
  std::getline(in, version);
  // (".dirty" follows it when tracked files differ from that commit)
  EXPECT_NE(version.find("+g" + rev), std::string::npos) << version << " (HEAD " << rev << "; rebuild?)";
}

TEST(Cli, BinaryExists) { ASSERT_TRUE(fs::exists(podia_bin)) << podia_bin << " (build the podia target)"; }

TEST(Cli, SimulateWalkerWritesTheThreeFiles) {
  Scratch s("ok");
  const fs::path dir = s.root / "out";
  ASSERT_EQ(run_podia("simulate --preset walker2 --set t_end=5 --out '" + dir.string() + "'",
                      s.root / "stdout", s.root / "stderr"),
            0)
      << lines(s.root / "stderr").size();
  // trajectory.csv: header, then t_end / sample_dt + 1 = 5 / 0.05 + 1 = 101 rows from t = 0 to 5
  const auto traj = lines(dir / "trajectory.csv");
  ASSERT_FALSE(traj.empty());
  EXPECT_EQ(traj[0], "t,x,y,beta,W,theta_0,theta_1,l_0,l_1,fa_0,fa_1");
  EXPECT_EQ(traj.size(), 1u + 101u);
  const auto first = split(traj[1], ','), last = split(traj.back(), ',');
  ASSERT_EQ(first.size(), 11u);
  ASSERT_EQ(last.size(), 11u);
  EXPECT_EQ(std::stod(first[0]), 0.0);
  EXPECT_EQ(std::stod(first[1]), 0.0);  // x(0) = 0, y(0) = y0 = 1
  EXPECT_EQ(std::stod(first[2]), 1.0);
  EXPECT_NEAR(std::stod(first[5]), 0.5235987755982988, 1e-15);  // theta_0(0) = pi/6
  EXPECT_NEAR(std::stod(last[0]), 5.0, 1e-12);
  EXPECT_GT(std::stod(last[1]), 1.0);  // it walked forward
  for (std::size_t i = 2; i < traj.size(); ++i)
    EXPECT_GT(std::stod(split(traj[i], ',')[0]), std::stod(split(traj[i - 1], ',')[0]));
  // events.csv: header t,foot,kind; kinds from the five names; feet 0 or 1
  const auto ev = lines(dir / "events.csv");
  ASSERT_GT(ev.size(), 5u);
  EXPECT_EQ(ev[0], "t,foot,kind");
  const std::set<std::string> kinds = {"detach", "attach", "push", "pull", "touch"};
  std::set<std::string> seen;
  for (std::size_t i = 1; i < ev.size(); ++i) {
    const auto f = split(ev[i], ',');
    ASSERT_EQ(f.size(), 3u) << ev[i];
    EXPECT_TRUE(kinds.count(f[2])) << ev[i];
    EXPECT_TRUE(f[1] == "0" || f[1] == "1") << ev[i];
    seen.insert(f[2]);
  }
  EXPECT_TRUE(seen.count("detach") && seen.count("attach") && seen.count("push") && seen.count("pull"));
  EXPECT_FALSE(seen.count("touch"));
  // run.json
  std::ifstream jin(dir / "run.json");
  const nlohmann::json j = nlohmann::json::parse(jin);
  for (const char* key : {"parameters", "seed", "podia_version", "final_state"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["parameters"]["t_end"], 5.0);
  EXPECT_EQ(j["parameters"]["feet"], 2);
  EXPECT_EQ(j["final_state"]["t"], 5.0);
  EXPECT_NEAR(j["final_state"]["x"].get<double>(), std::stod(last[1]), 1e-12);
  EXPECT_FALSE(j["status"]["failed"].get<bool>());
  EXPECT_FALSE(j["podia_version"].get<std::string>().empty());
  // nothing else (no leftover temporaries)
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.insert(e.path().filename().string());
    // the three tables, and the run figure (drawn by default; --no-images skips it)
#if PODIA_HAVE_RENDER
  EXPECT_EQ(files, (std::set<std::string>{"trajectory.csv", "events.csv", "run.json", "run.png"}));
#else
  EXPECT_EQ(files, (std::set<std::string>{"trajectory.csv", "events.csv", "run.json"}));
#endif
}

TEST(Cli, LayeringPresetThenFileThenSet) {
  Scratch s("layers");
  const fs::path dir = s.root / "out", cfg = s.root / "c.toml";
  std::ofstream(cfg) << "t_end = 3.0\nmg = 1.2\n";
  ASSERT_EQ(run_podia("simulate --preset walker2 --config '" + cfg.string() + "' --set t_end=2 --out '" +
                          dir.string() + "'",
                      s.root / "stdout", s.root / "stderr"),
            0);
  std::ifstream jin(dir / "run.json");
  const nlohmann::json j = nlohmann::json::parse(jin);
  EXPECT_EQ(j["parameters"]["t_end"], 2.0);                   // --set beats the file
  EXPECT_EQ(j["parameters"]["mg"], 1.2);                      // the file beats the preset (1.0)
  EXPECT_EQ(j["parameters"]["fmax"][0], 2.0);                 // the preset beats the default (1.0)
  EXPECT_EQ(lines(dir / "trajectory.csv").size(), 1u + 41u);  // 2 / 0.05 + 1
}

struct BadInput {
  const char* args;
  const char* key;
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoNamesTheKeyAndWritesNothing) {
  Scratch s("bad");
  const fs::path dir = s.root / "out";
  const int rc =
      run_podia("simulate --preset walker2 " + std::string(GetParam().args) + " --out '" + dir.string() + "'",
                s.root / "stdout", s.root / "stderr");
  EXPECT_EQ(rc, 2);
  const auto err = lines(s.root / "stderr");
  ASSERT_EQ(err.size(), 1u) << "stderr must be one line";
  EXPECT_NE(err[0].find(GetParam().key), std::string::npos) << err[0];
  EXPECT_TRUE(!fs::exists(dir) || fs::is_empty(dir)) << dir;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CliBadInput,
    ::testing::Values(BadInput{"--set foo=1", "foo"}, BadInput{"--set dt=-1", "dt"},
                      BadInput{"--set 'theta0=[0.1]'", "theta0"},
                      BadInput{"--set t_end=5 --set fmax=[1,2,3]", "fmax"}, BadInput{"--set feet=0", "feet"},
                      BadInput{"--set mg=0.5 --set 'stiffness=\"refuse\"' --set gamma=5000", "dt"}));

TEST(Cli, UnknownPresetExitsTwo) {
  Scratch s("preset");
  const fs::path dir = s.root / "out";
  EXPECT_EQ(run_podia("simulate --preset nosuch --out '" + dir.string() + "'", s.root / "stdout",
                      s.root / "stderr"),
            2);
  const auto err = lines(s.root / "stderr");
  ASSERT_EQ(err.size(), 1u);
  EXPECT_NE(err[0].find("nosuch"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir) && !fs::is_empty(dir));
}

TEST(Cli, AMistypedCommandPresetOrKeyIsNamedWithTheNearestName) {
  Scratch s("did-you-mean");
  const fs::path dir = s.root / "out";
  auto one_line = [&](const std::string& args) {
    EXPECT_EQ(run_podia(args, s.root / "stdout", s.root / "stderr"), 2) << args;
    const auto err = lines(s.root / "stderr");
    EXPECT_EQ(err.size(), 1u) << args;
    return err.empty() ? std::string() : err[0];
  };
  EXPECT_EQ(
      one_line("simulat --preset crawl"),
      "podia: error: unknown command 'simulat' (did you mean 'simulate'?) (podia --help lists the commands)");
  EXPECT_NE(one_line("simulate --preset crawll --out '" + dir.string() + "'").find("(did you mean 'crawl'?)"),
            std::string::npos);
  EXPECT_NE(one_line("simulate --preset crawl --set swtch_band=0.1 --out '" + dir.string() + "'")
                .find("'swtch_band': unknown key (did you mean 'switch_band'?)"),
            std::string::npos);
  // the sweep's axes and the [boundary] table name their nearest key too
  EXPECT_NE(
      one_line("sweep --preset phase-mg-fmax --set sweep.fmx=[1.0] --dry-run").find("(did you mean 'fmax'?)"),
      std::string::npos);
  EXPECT_NE(one_line("boundary --preset boundary-fmax --set boundary.resolutin=0.1 --dry-run")
                .find("(did you mean 'resolution'?)"),
            std::string::npos);
  // nothing near: no suggestion
  EXPECT_EQ(one_line("frobnicate"),
            "podia: error: unknown command 'frobnicate' (podia --help lists the commands)");
  EXPECT_FALSE(fs::exists(dir));
}

// Each subcommand's --help lists every preset of its family, read from the preset table: a preset
// added there appears in the help without a second list to keep.
TEST(Cli, HelpListsEveryPreset) {
  Scratch s("help");
  const struct {
    const char* command;
    std::vector<std::string_view> names;
  } families[] = {{"simulate", podia::presets::run_preset_names()},
                  {"converge", podia::presets::run_preset_names()},
                  {"sweep", podia::presets::sweep_preset_names()},
                  {"boundary", podia::presets::boundary_preset_names()}};
  for (const auto& f : families) {
    ASSERT_EQ(run_podia(std::string(f.command) + " --help", s.root / "stdout", s.root / "stderr"), 0)
        << f.command;
    std::string help = slurp(s.root / "stdout");
    for (char& c : help)
      if (c == '\n' || c == ',') c = ' ';
    help += ' ';
    EXPECT_GE(f.names.size(), 4u) << f.command;
    for (const std::string_view n : f.names) {
      std::string word(1, ' ');  // the name as a whole word of the list
      word.append(n).push_back(' ');
      EXPECT_NE(help.find(word), std::string::npos) << f.command << " --help lacks " << n;
    }
  }
}

}  // namespace
