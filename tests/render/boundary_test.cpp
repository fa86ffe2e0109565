// render/boundary.hpp: boundary.png from a boundary folder's files alone: the curves and bands on
// their own axes, and over a sweep's phase map of the same plane; a missing file is named.
#include "render/boundary.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace {

namespace fs = std::filesystem;

struct Folder {
  fs::path root;
  Folder() {
    root = fs::temp_directory_path() / ("podia_render_boundary_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "b");
    fs::create_directories(root / "s");
  }
  ~Folder() { fs::remove_all(root); }
  void write(const fs::path& p, const std::string& text) const { std::ofstream(root / p) << text; }
};

// an upper limit rising 1.0 -> 2.0 with mg 0.5 -> 2.5, +-0.1; mg = 1.5 has none
const char* kCsv =
    "mg,kind,estimate,interval_lo,interval_hi,bracket_lo,bracket_hi,probes,runs,note\n"
    "0.5,upper,1.0,0.9,1.1,0.99,1.0,6,96,\n1.5,no_limit,,,,,,0,0,no "
    "crossing\n2.5,upper,2.0,1.9,2.1,1.99,2.0,6,96,\n";
const char* kJson =
    R"({"boundary": {"outer": "mg", "inner": "fmax", "measure": "limits", "level": 0.5, "resolution": 0.01}})";

int red_pixels(const cv::Mat& img) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += p[2] > 180 && p[1] < 60 && p[0] < 60;  // the upper limit's line (BGR 30, 30, 210)
    }
  return n;
}

TEST(BoundaryFigure, DrawsTheCurvesAndOverAPhaseMap) {
  Folder f;
  f.write("b/boundary.csv", kCsv);
  f.write("b/boundary.json", kJson);
  const auto made = podia::render::render_boundary_dir((f.root / "b").string());
  ASSERT_EQ(made.size(), 1u);
  const cv::Mat alone = cv::imread(made[0]);
  ASSERT_FALSE(alone.empty());
  EXPECT_GT(red_pixels(alone), 100);  // the curve is drawn
  // over a 3 x 3 sweep of the same plane
  f.write(
      "s/sweep.json",
      R"({"kind": "grid", "axes": [{"name": "mg", "values": [0.5, 1.5, 2.5]}, {"name": "fmax", "values": [0.5, 1.5, 2.5]}]})");
  std::string cells =
      "cell,mg,fmax,runs,fail_fraction,crawl_fraction,bounce_fraction,p_mean,p_std,speed_mean,speed_std,cost_"
      "mean,cot_mean\n";
  for (int i = 0; i < 9; ++i)
    cells += std::to_string(i) + "," + std::to_string(0.5 + i / 3) + "," + std::to_string(0.5 + i % 3) +
             ",4,0,1,0,0.3,0,0.1,0,1,1\n";
  f.write("s/cells.csv", cells);
  const auto over = podia::render::render_boundary_dir((f.root / "b").string(), (f.root / "s").string());
  const cv::Mat on_map = cv::imread(over[0]);
  ASSERT_FALSE(on_map.empty());
  EXPECT_GT(red_pixels(on_map), 50);
  // a sweep of another plane is refused, naming it
  f.write(
      "s/sweep.json",
      R"({"kind": "grid", "axes": [{"name": "gamma", "values": [1, 2, 3]}, {"name": "fmax", "values": [0.5, 1.5, 2.5]}]})");
  EXPECT_THROW(podia::render::render_boundary_dir((f.root / "b").string(), (f.root / "s").string()),
               std::runtime_error);
}

TEST(BoundaryFigure, AMissingFileIsNamed) {
  Folder f;
  try {
    podia::render::render_boundary_dir((f.root / "b").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("boundary.json"), std::string::npos);
  }
}

}  // namespace
