// ensemble/sweep.hpp parse_sweep, fuzzed in process: thousands of seeded random edits of a
// valid sweep file and of an initial_states_file. Each must resolve or be refused with a
// ConfigError (what podia reports as exit 2); any other exception would be exit 1 for bad
// input. (tests/apps/faults_cli_test.cpp runs fewer cases through podia itself, where a crash,
// a signal or a hang is caught by a timeout.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "config/run_config.hpp"
#include "ensemble/sweep.hpp"
#include "tests/fuzz_mutate.hpp"

namespace {

namespace fs = std::filesystem;

/// "ok", "config: MESSAGE" (a ConfigError), or what else escaped.
std::string outcome(const std::string& toml_text, const fs::path& base) {
  try {
    const podia::SweepSpec s = podia::parse_sweep(podia::parse_toml(toml_text, "fuzz.toml"), base.string());
    (void)s.runs();
    return "ok";
  } catch (const podia::ConfigError& e) {
    return std::string("config: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("other exception: ") + e.what();
  }
}

TEST(SweepFuzz, MutatedSweepFilesAndStatesFilesAreResolvedOrRefusedAsBadInput) {
  const fs::path dir = fs::temp_directory_path() / ("podia_sweep_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string toml =
      "[model]\npreset = \"crawl\"\ngamma = 50.0\nt_end = 4\ndt = 0.01\n"
      "[sweep]\nmg = {from = 0.5, to = 3.0, steps = 3}\nfmax = [0.5, 1.0, 1.5]\ninitial_states = 2\n"
      "order = [\"mg\", \"fmax\"]\n[measure]\nmetric_from = 3\nmetric_to = 4\nspectrum_from = 2\n"
      "spectrum_to = 4\nstroke_from = 2\nstroke_to = 4\n[rule]\nstall_speed = 0.05\nbounce_p = 0.8\n";
  const std::string states =
      "theta_0,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9,y0\n"
      "0,0.1,0.2,0.3,0.4,0.5,-0.1,-0.2,-0.3,-0.4,1\n0.3,0.2,0.1,0,-0.1,-0.2,-0.3,0.4,0.5,0.1,1.1\n";
  const std::string toml_states =
      "[model]\npreset = \"crawl\"\nt_end = 4\n[sweep]\nfmax = [0.8, 1.2]\ninitial_states_file = "
      "\"states.csv\"\n";
  ASSERT_EQ(outcome(toml, dir), "ok");
  auto bad_input = [](const std::string& o) { return o.rfind("config: ", 0) == 0; };
  std::mt19937 rng(1812);
  int ok = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = toml;
    for (int k = 0, edits = 1 + int(rng() % 3); k < edits; ++k) t = podia::test::mutate(t, rng);
    const std::string o = outcome(t, dir);
    ok += o == "ok";
    ASSERT_TRUE(o == "ok" || bad_input(o)) << o << "\n--- sweep file:\n" << t;
  }
  for (int i = 0; i < 1500; ++i) {
    std::string c = states;
    for (int k = 0, edits = 1 + int(rng() % 3); k < edits; ++k) c = podia::test::mutate(c, rng);
    std::ofstream(dir / "states.csv", std::ios::trunc) << c;
    const std::string o = outcome(toml_states, dir);
    ok += o == "ok";
    ASSERT_TRUE(o == "ok" || bad_input(o)) << o << "\n--- states file:\n" << c;
  }
  EXPECT_GT(ok, 100) << "the edits should leave some inputs valid";
  fs::remove_all(dir);
}

}  // namespace
