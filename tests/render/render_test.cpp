// Tests for podia::render: the figures are decoded again and checked pixel by pixel against
// the data they were drawn from (cell colours, colour bar order, failure colour, labels,
// sizes that follow the grid), the movie is read back, and bad input throws naming the file.
#include "render/render.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "render/grid_map.hpp"
#include "render/phase_extras.hpp"
#include "render/plot.hpp"
#include "render/run_data.hpp"
#include "render/run_figure.hpp"
#include "render/table.hpp"

namespace fs = std::filesystem;
using namespace podia::render;

namespace {

/// A fresh output folder in the build tree (kept after the run, so the images can be looked at).
fs::path out_dir(const std::string& name) {
  const fs::path d = fs::path(PODIA_BINARY_DIR) / "tests" / "render_out" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

/// A synthetic (mg, fmax) grid: p rises with fmax, bounce where fmax is high, failure in the
/// low-fmax column and the top-left corner.
fs::path grid_sweep(const std::string& name, int nx, int ny) {
  const fs::path d = out_dir(name);
  std::string axes_mg, axes_f;
  for (int i = 0; i < nx; ++i) axes_mg += (i ? ", " : "") + fmt_num(1.0 + 0.1 * i);
  for (int j = 0; j < ny; ++j) axes_f += (j ? ", " : "") + fmt_num(0.8 + 0.05 * j);
  write(d / "sweep.json",
        R"({"kind": "grid", "axes": [{"name": "mg", "values": [)" + axes_mg +
            R"(]}, {"name": "fmax", "values": [)" + axes_f +
            R"(]}], "model": {"gamma": 50, "feet": 10, "spacing": 1, "terrain": "flat", "t_end": 100}})");
  std::string cells =
      "cell,mg,fmax,runs,fail_fraction,crawl_fraction,bounce_fraction,p_mean,p_std,speed_mean,speed_std,cost_"
      "mean,cot_mean\n";
  int k = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i, ++k) {
      const double u = nx > 1 ? double(i) / (nx - 1) : 0.0, v = ny > 1 ? double(j) / (ny - 1) : 0.0;
      const bool fail = i == 0 || (u < 0.3 && v > 0.7);
      const double bounce = v > 0.5 + 0.3 * u ? 1.0 : v > 0.4 + 0.3 * u ? 0.5 : 0.0;
      const double p = 0.2 + 0.8 * v * (0.5 + 0.5 * u);
      cells += std::to_string(k) + "," + fmt_num(1.0 + 0.1 * i, 8) + "," + fmt_num(0.8 + 0.05 * j, 8) +
               ",20," + (fail ? "0.9" : "0.1") + "," + fmt_num(1 - bounce) + "," + fmt_num(bounce) + "," +
               (fail ? std::string("nan") : fmt_num(p, 8)) + ",0.05,1.2,0.1," + fmt_num(2 + 3 * u + v, 8) +
               "," + fmt_num(0.5 + u * v, 8) + "\n";
    }
  write(d / "cells.csv", cells);
  write(d / "results.csv", "run,cell,mg,fmax,status\n0,0,1,0.8,ok\n");
  return d;
}

cv::Mat read_png(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty()) << path;
  return m;
}

int dark_pixels(const cv::Mat& img, const cv::Rect& r) {
  int n = 0;
  const cv::Rect c = r & cv::Rect(0, 0, img.cols, img.rows);
  for (int y = c.y; y < c.y + c.height; ++y)
    for (int x = c.x; x < c.x + c.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += p[0] + p[1] + p[2] < 300;
    }
  return n;
}

/// The checks every grid map must pass; returns the layout for size comparisons.
GridLayout check_grid_map(const fs::path& dir, GridQuantity q) {
  const Sweep s = read_sweep(dir.string());
  const GridMapSpec spec = grid_map_spec(s, q);
  const GridLayout L = layout_grid_map(spec);
  const cv::Mat img = read_png((dir / grid_map_file(q)).string());
  EXPECT_EQ(img.cols, L.image.width);
  EXPECT_EQ(img.rows, L.image.height);
  EXPECT_EQ(L.plot.width, L.nx * L.cw);
  EXPECT_EQ(L.plot.height, L.ny * L.ch);
  EXPECT_TRUE((cv::Rect(0, 0, img.cols, img.rows) & L.plot) == L.plot);

  // each cell's centre shows the colour map of its value, or the failure colours
  int failed = 0, coloured = 0;
  for (int iy = 0; iy < L.ny; ++iy)
    for (int ix = 0; ix < L.nx; ++ix) {
      const cv::Rect r = L.cell(ix, iy);
      const cv::Vec3b px = img.at<cv::Vec3b>(r.y + r.height / 2, r.x + r.width / 2);
      const std::size_t i = std::size_t(iy) * std::size_t(L.nx) + std::size_t(ix);
      if (spec.failed[i]) {
        EXPECT_TRUE(px == kFailFill || px == kFailHatch) << "failed cell " << ix << "," << iy;
        ++failed;
      } else {
        const cv::Vec3b want = viridis((spec.value.value[i] - spec.lo) / (spec.hi - spec.lo));
        EXPECT_EQ(px, want) << grid_map_file(q) << " cell " << ix << "," << iy << " value "
                            << spec.value.value[i];
        ++coloured;
      }
    }
  EXPECT_GT(failed, 0);
  EXPECT_GT(coloured, 0);
  // the failure grey is not a colour the map uses
  EXPECT_GT(
      cv::norm(cv::Vec3d(viridis_table()[std::size_t(viridis_index(kFailFill))]) - cv::Vec3d(kFailFill)),
      60.0);

  // the colour bar runs monotonically from the bottom of the map to the top
  int prev = -1;
  const int x = L.bar.x + L.bar.width / 2;
  for (int y = L.bar.y + L.bar.height - 1; y >= L.bar.y; --y) {
    const int k = viridis_index(img.at<cv::Vec3b>(y, x));
    EXPECT_GE(k, prev) << "colour bar row " << y;
    prev = k;
  }
  EXPECT_LE(viridis_index(img.at<cv::Vec3b>(L.bar.y + L.bar.height - 1, x)), 2);
  EXPECT_GE(viridis_index(img.at<cv::Vec3b>(L.bar.y, x)), 253);

  // tick labels were drawn, and the title band holds text
  EXPECT_GT(dark_pixels(img, L.xticks), 20);
  EXPECT_GT(dark_pixels(img, L.yticks), 20);
  EXPECT_GT(dark_pixels(img, {L.bar.x + L.bar.width + 6, L.bar.y, 40, L.bar.height}), 20);
  EXPECT_GT(dark_pixels(img, {0, 0, img.cols, L.plot.y - 2}), 50);
  return L;
}

/// A synthetic ten-foot run: feet sweeping back and forth, one detached now and then.
fs::path synthetic_run(const std::string& name, double t_end) {
  const fs::path d = out_dir(name);
  const int N = 10;
  std::string csv = "t,x,y,beta,W";
  for (const char* c : {"theta", "l", "fa"})
    for (int n = 0; n < N; ++n) csv += std::string(",") + c + "_" + std::to_string(n);
  csv += "\n";
  for (int i = 0; i * 0.05 <= t_end + 1e-9; ++i) {
    const double t = i * 0.05;
    csv += fmt_num(t, 10) + "," + fmt_num(0.8 * t, 10) + "," +
           fmt_num(1.2 + 0.1 * std::sin(2 * std::numbers::pi * 0.5 * t), 10) + "," +
           fmt_num(0.02 * std::sin(t), 10) + "," + fmt_num(0.3 * t, 10);
    std::string th, l, fa;
    for (int n = 0; n < N; ++n) {
      const double ph = 2 * std::numbers::pi * (0.5 * t + 0.37 * n);
      const double a = 0.5 * std::sin(ph);
      const bool detached = std::cos(ph) > 0.95;
      th.append(",").append(fmt_num(a, 10));
      l.append(",").append(detached ? std::string("nan") : fmt_num(1.2 / std::cos(a), 10));
      fa.append(",").append(fmt_num(detached ? 0.0 : (a > 0 ? -0.5 : 0.5), 10));
    }
    csv += th + l + fa + "\n";
  }
  write(d / "trajectory.csv", csv);
  write(d / "events.csv", "t,foot,kind\n0,0,attach\n0,0,push\n");
  write(d / "run.json",
        R"({"preset": "synthetic", "parameters": {"feet": 10, "spacing": 1, "fmax": [1,1,1,1,1,1,1,1,1,1],
    "mg": 1.5, "gamma": 50, "l_min": 1, "l_max": 2, "dtheta": 0.5236, "direction": 1, "terrain": "wavy",
    "wave_amplitude": 0.2, "wave_length": 1, "body_length": 10}, "status": {"failed": false, "failure": "none"}})");
  return d;
}

}  // namespace

TEST(Table, ReadsNumbersAndText) {
  const Table t = Table::parse("a,b,status\n1,nan,ok\n2.5,3,failed\n", "x.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.numbers("a")[1], 2.5);
  EXPECT_TRUE(std::isnan(t.numbers("b")[0]));
  EXPECT_TRUE(std::isnan(t.numbers("status")[0]));
  EXPECT_EQ(t.text("status")[1], "failed");
}

TEST(Table, WrongCellCountNamesFileAndLine) {
  try {
    Table::parse("a,b\n1,2\n3\n", "dir/cells.csv");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dir/cells.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Table::parse("a,b\n1,2\n", "t.csv").numbers("c"), std::runtime_error);
}

TEST(Table, OrderParameterByHand) {
  const double eps = std::numbers::pi / 50;
  EXPECT_EQ(order_parameter({0.1, 0.1, 0.1}, eps), 1.0);           // one cluster: 2 / 1, capped
  EXPECT_EQ(order_parameter({-0.5, -0.49, 0.5, 0.51}, eps), 1.0);  // two clusters
  EXPECT_EQ(order_parameter({-0.9, -0.3, 0.3, 0.9}, eps), 0.5);    // four
  EXPECT_NEAR(order_parameter({-1.0, -0.5, 0.0, 0.5, 1.0, 1.5}, eps), 1.0 / 3, 1e-12);
}

TEST(GridMap, ThreeByThree) {
  const fs::path d = grid_sweep("grid3x3", 3, 3);
  const auto files = render_sweep_dir(d.string());
  ASSERT_EQ(files.size(), 5u);  // cost_transport.png is the cost map x the window: not drawn
  for (const auto& f : files) EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_FALSE(fs::exists(d / "cost_transport.png"));
  // podia sweep draws the categorical gait map and the failure map too, the same pixels as
  // render_phase_extras (what podia reproduce drew them with)
  const cv::Mat gait = read_png((d / "phase_gait.png").string()),
                fail = read_png((d / "phase_fail.png").string());
  const fs::path again = grid_sweep("grid3x3_extras", 3, 3);
  ASSERT_EQ(render_phase_extras(again.string()).size(), 2u);
  EXPECT_EQ(cv::norm(gait, read_png((again / "phase_gait.png").string()), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(fail, read_png((again / "phase_fail.png").string()), cv::NORM_INF), 0);
  for (GridQuantity q : {GridQuantity::p, GridQuantity::bounce, GridQuantity::cost_locomotion})
    check_grid_map(d, q);
  // drawn on request, it is a map of its own
  save_png(draw_grid_map(grid_map_spec(read_sweep(d.string()), GridQuantity::cost_transport)),
           (d / grid_map_file(GridQuantity::cost_transport)).string());
  check_grid_map(d, GridQuantity::cost_transport);
}

TEST(GridMap, SizesFollowTheGrid) {
  const fs::path small = grid_sweep("grid3x3b", 3, 3), big = grid_sweep("grid40x25", 40, 25);
  render_sweep_dir(small.string());
  render_sweep_dir(big.string());
  const GridLayout a = check_grid_map(small, GridQuantity::p), b = check_grid_map(big, GridQuantity::p);
  check_grid_map(big, GridQuantity::bounce);
  check_grid_map(big, GridQuantity::cost_locomotion);
  EXPECT_GT(a.cw, b.cw);                  // cells shrink as the grid grows ...
  EXPECT_GE(b.plot.width, a.plot.width);  // ... while the plot does not
  EXPECT_GT(b.xstep, 1);                  // 40 columns: not every column labelled
  EXPECT_LT(b.image.width, 1400);
  const cv::Mat img = read_png((big / "phase_p.png").string());
  EXPECT_EQ(img.cols, b.image.width);
}

TEST(GridMap, LargeGridStaysBounded) {
  const GridMapSpec s = [] {
    GridMapSpec s;
    s.xname = "mg", s.yname = "fmax", s.bar_label = "p", s.title = "t";
    for (int i = 0; i < 200; ++i) s.xv.push_back(i * 0.01), s.yv.push_back(i * 0.01);
    s.value.nx = s.value.ny = 200;
    s.value.value.assign(40000, 0.5);
    s.failed.assign(40000, 0);
    return s;
  }();
  const GridLayout L = layout_grid_map(s);
  EXPECT_GE(L.cw, 2);
  EXPECT_LT(L.image.width, 1200);
  EXPECT_LT(L.image.height, 1000);
  const cv::Mat img = draw_grid_map(s);
  EXPECT_EQ(img.size(), L.image);
}

TEST(GridMap, MalformedCellsThrowNamingTheFile) {
  const fs::path d = grid_sweep("bad_cells", 3, 3);
  std::ofstream(d / "cells.csv", std::ios::app) << "99,1.0,0.8\n";
  try {
    render_sweep_dir(d.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cells.csv:11"), std::string::npos) << e.what();
  }
  const fs::path m = grid_sweep("missing_col", 3, 3);
  write(m / "cells.csv", "cell,mg,fmax,runs\n0,1,0.8,20\n");
  try {
    render_sweep_dir(m.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cells.csv: no column"), std::string::npos) << e.what();
  }
}

// Found by the fuzz (tests/fuzz/fuzz_cli.cpp): a cells.csv without the cost column drew the p
// and bounce maps and then failed, leaving two images redrawn by a failed command. Every
// figure is drawn before the first is saved: the folder is as it was.
TEST(GridMap, AFigureThatCannotBeDrawnLeavesTheImagesAsTheyWere) {
  const fs::path d = grid_sweep("no_cost", 3, 3);
  std::string cells;
  {
    std::ifstream in(d / "cells.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    cells = ss.str();
  }
  const std::size_t at = cells.find("cost_mean");
  ASSERT_NE(at, std::string::npos);
  write(d / "cells.csv", cells.replace(at, 9, "cost_gone"));
  write(d / "phase_p.png", "an old image");
  try {
    render_sweep_dir(d.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'cost_mean'"), std::string::npos) << e.what();
  }
  std::ifstream old(d / "phase_p.png");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(old), {}), "an old image");
  EXPECT_FALSE(fs::exists(d / "phase_bounce.png"));
  EXPECT_FALSE(fs::exists(d / "cost_locomotion.png"));
}

TEST(SweepFigures, MonteCarloRobustness) {
  const fs::path d = out_dir("montecarlo");
  write(d / "sweep.json",
        R"({"kind": "montecarlo", "axes": [{"name": "theta0_std", "values": [0, 0.1, 0.2, 0.3, 0.4, 0.5]}],
    "model": {"feet": 10, "mg": 1.5, "gamma": 50, "fmax": [1,1,1,1,1,1,1,1,1,1]}})");
  std::string csv =
      "run,cell,theta0_std,state,status,failure,failure_time,gait,x_displacement,mean_speed,mean_height,mean_"
      "p\n";
  int run = 0;
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 20; ++i, ++run) {
      const bool fail = (i * 7 + k * 3) % 20 < 3 * k;
      const double wob = std::sin(run * 1.7);
      csv += std::to_string(run) + "," + std::to_string(k) + "," + fmt_num(0.1 * k) + "," +
             std::to_string(i) + "," + (fail ? "failed,touch,42.5,unstable," : "ok,none,nan,crawl,") +
             fmt_num(215 + 3 * wob * (1 + k)) + ",2.1," + fmt_num(1.17 + 0.01 * wob) + "," +
             fmt_num(0.3 + 0.03 * wob) + "\n";
    }
  write(d / "results.csv", csv);
  const auto files = render_sweep_dir(d.string());
  ASSERT_EQ(files.size(), 1u);
  const cv::Mat img = read_png(files[0]);
  EXPECT_GT(img.cols, 800);
  EXPECT_GT(dark_pixels(img, {0, 0, img.cols, img.rows}), 2000);
}

TEST(SweepFigures, OneAxisGrid) {
  const fs::path d = out_dir("grid1d");
  write(
      d / "sweep.json",
      R"({"kind": "grid", "axes": [{"name": "fmax", "values": [0.8, 1.0, 1.2, 1.4]}], "model": {"mg": 1.5, "gamma": 50}})");
  write(d / "cells.csv",
        "cell,fmax,runs,fail_fraction,crawl_fraction,bounce_fraction,p_mean,p_std,speed_mean,speed_std,cost_"
        "mean,cot_mean\n"
        "0,0.8,10,1,0,0,nan,nan,nan,nan,nan,nan\n1,1.0,10,0,1,0,0.3,0.05,2.1,0.1,3,0.6\n"
        "2,1.2,10,0,0.5,0.5,0.6,0.3,2.6,0.2,4,0.8\n3,1.4,10,0.2,0,0.8,0.97,0.02,2.9,0.1,5,1.1\n");
  const auto files = render_sweep_dir(d.string());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(fs::path(files[0]).filename(), "sweep_1d.png");
  EXPECT_FALSE(read_png(files[0]).empty());
}

TEST(RunFigure, SpectrumFindsTheBobbingFrequency) {
  const RunData r = read_run(synthetic_run("spectrum", 100).string());
  const Spectrum s = y_spectrum(r);
  ASSERT_FALSE(s.freq.empty());
  EXPECT_EQ(s.t0, 50.0);
  std::size_t kp = 0;
  for (std::size_t k = 0; k < s.amp.size(); ++k)
    if (s.amp[k] > s.amp[kp]) kp = k;
  EXPECT_NEAR(s.freq[kp], 0.5, 0.021);
  EXPECT_NEAR(s.amp[kp], 0.1, 0.01);
}

TEST(RunFigure, PngAndMovieReadBack) {
  const fs::path d = synthetic_run("run", 30);
  const auto files = render_run_dir(d.string(), true, 40);
  ASSERT_EQ(files.size(), 2u);
  const cv::Mat png = read_png(files[0]);
  EXPECT_GT(png.cols, 1000);
  EXPECT_GT(png.rows, 900);
  cv::VideoCapture cap(files[1], cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened()) << files[1];
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) {
    EXPECT_EQ(f.cols, 960);
    EXPECT_EQ(f.rows, 540);
    ++frames;
  }
  EXPECT_EQ(frames, 40);
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

TEST(RunFigure, MissingColumnThrows) {
  const fs::path d = out_dir("bad_run");
  write(d / "trajectory.csv", "t,x,beta\n0,0,0\n");
  try {
    render_run_dir(d.string(), false);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv: no column 'y'"), std::string::npos) << e.what();
  }
}

// Found by the fuzz (tests/fuzz/fuzz_cli.cpp): a damaged fa_ column name (fa}1) left fewer fa
// columns than feet, and drawing the run read past them (a segfault); now a one-line error.
TEST(RunFigure, FewerForceColumnsThanFeetThrows) {
  const fs::path d = out_dir("bad_fa");
  write(d / "trajectory.csv",
        "t,x,y,beta,W,theta_0,theta_1,l_0,l_1,fa_0,fa}1\n0,0,1,0,0,0.1,-0.1,1.1,1.1,0.5,0.5\n"
        "0.05,0.01,1,0,0,0.1,-0.1,1.1,1.1,0.5,0.5\n");
  try {
    render_run_dir(d.string(), false);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv: 2 theta columns but 1 fa columns"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "run.png"));
}

TEST(Markup, SymbolsSubscriptsAndPlainText) {
  EXPECT_EQ(axis_symbol("fmax"), "$F_{max}$");
  EXPECT_EQ(axis_symbol("gamma"), "$gamma$");
  EXPECT_EQ(axis_symbol("mg"), "$mg$");
  EXPECT_EQ(axis_symbol("no_such_key"), "no_such_key");
  EXPECT_EQ(plain_text("$F_{max}$"), "F_max");
  EXPECT_EQ(plain_text("order $p(t)$, $Delta theta$ = $pi/6$"), "order p(t), Delta theta = pi/6");
  EXPECT_EQ(plain_text("$theta_{max}$ rad"), "theta_max rad");
  // a Greek letter is a drawn glyph, narrower than its spelled name, and it inks the image
  EXPECT_LT(text_box("$gamma$", kLabelScale).width, text_box("gamma", kLabelScale).width);
  EXPECT_GT(text_box("$gamma$", kLabelScale).width, 4);
  EXPECT_EQ(text_box("$F_{max}$", kLabelScale).height, text_box("F", kLabelScale).height);
  for (const char* g :
       {"$alpha$", "$beta$", "$gamma$", "$Delta$", "$theta$", "$phi$", "$lambda$", "$mu$", "$pi$"}) {
    cv::Mat img(40, 60, CV_8UC3, kWhite);
    draw_text(img, g, {5, 5}, kLabelScale, -1, -1);
    EXPECT_GT(dark_pixels(img, {0, 0, 60, 40}), 3) << g;
  }
  // the subscript is smaller than the base letters: "F_{max}" is narrower than "Fmax"
  EXPECT_LT(text_box("$F_{max}$", kLabelScale).width, text_box("Fmax", kLabelScale).width);
}

TEST(Ticks, OneTwoFiveAndPiFractions) {
  EXPECT_EQ(nice_ticks(0, 1, 4), (std::vector<double>{0, 0.5, 1}));  // never 0.25 steps
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const double pi = std::numbers::pi;
  const auto t = pi_ticks(0, pi / 2, 4);
  ASSERT_EQ(t.size(), 4u);
  std::vector<std::string> lab;
  for (double v : t) lab.push_back(pi_label(v));
  EXPECT_EQ(lab, (std::vector<std::string>{"0", "$pi/6$", "$pi/3$", "$pi/2$"}));
  EXPECT_EQ(pi_label(2 * pi / 3), "$2pi/3$");
  EXPECT_EQ(pi_label(-pi), "-$pi$");
  EXPECT_EQ(pi_label(0.5236), "0.5236");  // not a fraction of pi: the number
  EXPECT_EQ(tick_label(0.5, false), "0.5");
  EXPECT_TRUE(is_angle_axis("dtheta"));
  EXPECT_FALSE(is_angle_axis("fmax"));
}

TEST(GridMap, TicksAtRoundValuesAndPiFractions) {
  GridMapSpec s;
  s.title = "t";
  for (int i = 0; i < 21; ++i) s.xv.push_back(0.5 + 0.125 * i);                 // 0.5 .. 3 in 1/8 steps
  for (int j = 0; j < 6; ++j) s.yv.push_back(std::numbers::pi / 12 * (j + 1));  // pi/12 .. pi/2
  s.ypi = true;
  s.value.nx = 21, s.value.ny = 6;
  s.value.value.assign(21 * 6, 0.5);
  s.xname = axis_symbol("mg"), s.yname = axis_symbol("dtheta");
  const GridLayout L = layout_grid_map(s);
  ASSERT_GE(L.xtick_label.size(), 3u);
  const double step = std::stod(L.xtick_label[1]) - std::stod(L.xtick_label[0]);
  const double mag = std::pow(10.0, std::floor(std::log10(step)));
  const double m = step / mag;
  EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9) << step;
  for (std::size_t k = 0; k < L.xtick_label.size(); ++k) {
    const double v = std::stod(L.xtick_label[k]);
    EXPECT_NEAR(v / step, std::round(v / step), 1e-9) << L.xtick_label[k];
    EXPECT_NEAR(L.xtick_at[k], (v - 0.5) / 0.125, 1e-9);  // placed by value between cell centres
  }
  bool sixth = false;
  for (const auto& l : L.ytick_label) {
    EXPECT_NE(l.find("pi"), std::string::npos) << l;
    sixth = sixth || l == "$pi/6$";
  }
  EXPECT_TRUE(sixth);
  EXPECT_FALSE(draw_grid_map(s).empty());
}

TEST(RunFigure, PanelsFootColoursAndStates) {
  // foot colours: tab10 for up to 10 feet, all far apart
  for (int a = 0; a < 10; ++a)
    for (int b = a + 1; b < 10; ++b)
      EXPECT_GT(cv::norm(series_color(a, 10) - series_color(b, 10)), 60.0) << a << " " << b;
  RunData w;  // a two-foot point-mass walker
  w.feet = 2;
  w.spacing = 0;
  w.t = {0, 1, 2};
  w.x = {0, 1, 2};
  w.y = {1, 1, 1};
  w.beta = {0, 0, 0};
  w.W = {0, 0, 0};
  w.theta = {{0.1, 0.2, 0.3}, {-0.1, -0.2, -0.3}};
  w.l = {{1.2, NAN, 1.3}, {1.1, 1.1, 1.1}};
  w.fa = {{0.5, 0, -0.4}, {0, 0, 0}};
  const auto p = run_figure_panels(w);
  EXPECT_EQ(std::count(p.begin(), p.end(), "tilt"), 0);
  EXPECT_EQ(std::count(p.begin(), p.end(), "order"), 0);
  EXPECT_EQ(std::count(p.begin(), p.end(), "raster"), 1);
  EXPECT_EQ(foot_state(w, 0, 0), FootState::push);
  EXPECT_EQ(foot_state(w, 0, 1), FootState::detached);
  EXPECT_EQ(foot_state(w, 0, 2), FootState::pull);
  EXPECT_EQ(foot_state(w, 1, 0), FootState::push);  // F_a = 0, behind: the control law's push side
  const RunData r = read_run(synthetic_run("panels", 20).string());
  const auto q = run_figure_panels(r);
  EXPECT_EQ(std::count(q.begin(), q.end(), "tilt"), 1);
  EXPECT_EQ(std::count(q.begin(), q.end(), "order"), 1);
  EXPECT_EQ(std::count(q.begin(), q.end(), "raster-end"), 1);  // 20 time units: the zoom
  EXPECT_EQ(std::count(p.begin(), p.end(), "raster-end"), 0);  // 2 time units: none
  // the state rasters are drawn in the exact state colours
  const cv::Mat img = run_figure(r);
  int push = 0, pull = 0;
  const cv::Vec3b cp(190, 110, 30), cq(45, 45, 205);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      push += v == cp;
      pull += v == cq;
    }
  EXPECT_GT(push, 5000);
  EXPECT_GT(pull, 5000);
}

TEST(PhaseExtras, CategoricalGaitKey) {
  const fs::path d = grid_sweep("extras", 8, 6);
  const auto files = render_phase_extras(d.string());
  ASSERT_EQ(files.size(), 2u);
  const cv::Mat img = read_png((d / "phase_gait.png").string());
  // crawl and bounce cells and key blocks in their category colours; no continuous bar (no
  // viridis(0): unstable cells are the hatched failure grey)
  int crawl = 0, bounce = 0, low = 0;
  const cv::Vec3b c = viridis(0.5), b = viridis(1.0), z = viridis(0.0);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      crawl += v == c;
      bounce += v == b;
      low += v == z;
    }
  EXPECT_GT(crawl, 100);
  EXPECT_GT(bounce, 100);
  EXPECT_EQ(low, 0);
}

TEST(Units, AsteriasScalesFromTableOne) {
  RunData r = read_run(synthetic_run("units", 10).string());
  r.l_max = 2, r.mg = 1.5, r.gamma = 50;
  const Units m = units_for("model", r);
  EXPECT_FALSE(m.physical());
  EXPECT_EQ(m.label("$x$", 'L'), "$x$");
  const Units u = units_for("asterias", r);
  EXPECT_TRUE(u.physical());
  EXPECT_DOUBLE_EQ(u.L, 4.0);                             // 8 mm / l_max
  EXPECT_NEAR(u.F, 4.625 * 9.81 / 1.5, 1e-12);            // wet weight / mg, mN
  EXPECT_NEAR(u.T, std::sqrt(50 * 0.004 / 9.81), 1e-12);  // sqrt(gamma L / g), s
  EXPECT_EQ(u.label("$x$", 'L'), "$x$ (mm)");
  EXPECT_EQ(u.label("$t$", 'T'), "$t$ (s)");
  EXPECT_EQ(u.label("$F_{a,n}$", 'F'), "$F_{a,n}$ (mN)");
  const RunData s = in_units(r, u);
  EXPECT_DOUBLE_EQ(s.t.back(), r.t.back() * u.T);
  EXPECT_DOUBLE_EQ(s.x[7], r.x[7] * u.L);
  EXPECT_DOUBLE_EQ(s.l_max, 8.0);
  EXPECT_DOUBLE_EQ(s.fa[3][5], r.fa[3][5] * u.F);
  EXPECT_DOUBLE_EQ(s.theta[2][4], r.theta[2][4]);  // angles stay radians
  EXPECT_THROW(units_for("furlongs", r), std::runtime_error);
  const auto files = render_run_dir(r.dir, false, 10, "asterias");
  ASSERT_EQ(files.size(), 1u);
  EXPECT_FALSE(read_png(files[0]).empty());
}

TEST(RunFigure, ManyFeetAreRasters) {
  // 12 feet: no per-foot lines (tab10 has 10 colours); the angle, length and force panels are
  // viridis rasters, so the figure holds many viridis pixels, which the 10-foot figure does not
  RunData r = read_run(synthetic_run("many", 20).string());
  auto count_viridis = [](const cv::Mat& img) {
    std::set<std::tuple<int, int, int>> v;
    for (const auto& c : viridis_table()) v.insert({c[0], c[1], c[2]});
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        n += v.count({p[0], p[1], p[2]}) > 0;
      }
    return n;
  };
  const int ten = count_viridis(run_figure(r));
  for (auto* q : {&r.theta, &r.l, &r.fa}) {
    q->push_back(q->at(0));
    q->push_back(q->at(1));
  }
  r.feet = 12;
  const int twelve = count_viridis(run_figure(r));
  EXPECT_GT(twelve, ten + 3 * 50000) << ten;
}
