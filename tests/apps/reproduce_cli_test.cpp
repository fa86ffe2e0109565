// apps/reproduce_cmd.cpp: `podia reproduce --quick` runs every case of MODEL.md §3 and writes
// REPORT.md with one verdict per claim, beside the figures it names; run again into its own
// folder, it replaces its outputs and keeps a user's files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

TEST(ReproduceCli, QuickWritesAReportWhoseFiguresExist) {
  const fs::path dir = fs::temp_directory_path() / ("podia_reproduce_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string cmd = "'" + std::string(PODIA_BINARY_DIR) + "/apps/podia' reproduce --quick --out '" +
                          dir.string() + "' >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream in(dir / "REPORT.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string report = ss.str();
  // one table row per claim, each with a verdict
  int rows = 0, verdicts = 0;
  std::istringstream lines(report);
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("| ", 0) == 0 && l.find("---") == std::string::npos &&
        l.find("| figure |") == std::string::npos) {
      ++rows;
      verdicts += l.find("| agrees |") != std::string::npos || l.find("| **differs** |") != std::string::npos;
    }
  }
  EXPECT_GE(rows, 12);
  EXPECT_EQ(rows, verdicts);
  // the walker's measured speed is MODEL.md §5's 0.68 (an independent integrator)
  EXPECT_NE(report.find("mean speed 0.679"), std::string::npos) << report;
#if PODIA_HAVE_RENDER
  // every image the report links to was written
  const std::regex link(R"(\]\(([^)]+\.png)\))");
  int images = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), link); it != std::sregex_iterator();
       ++it) {
    EXPECT_TRUE(fs::exists(dir / (*it)[1].str())) << (*it)[1].str();
    ++images;
  }
  EXPECT_GE(images, 7 + 2 + 12);
#endif
  // run again into its own folder: its outputs are replaced, a user's files inside are kept
  // (podia never deletes a folder)
  for (const char* sub : {"phase-mg-fmax", "runs/crawl"})
    std::ofstream(dir / sub / "mine.txt") << "my notes\n";
  const int again = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(again) && WEXITSTATUS(again) == 0);
  for (const char* sub : {"phase-mg-fmax", "runs/crawl"})
    EXPECT_TRUE(fs::exists(dir / sub / "mine.txt")) << sub;
  EXPECT_TRUE(fs::exists(dir / "phase-mg-fmax" / "results.csv"));
  EXPECT_TRUE(fs::exists(dir / "REPORT.md"));
  fs::remove_all(dir);
}

}  // namespace
