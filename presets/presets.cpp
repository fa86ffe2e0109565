#include "presets/presets.hpp"

#include <array>
#include <utility>

namespace podia::presets {
namespace {

// The ten-foot cases share mg = 1.5, gamma = 50 and one seeded random start (MODEL.md §3);
// the seed is one whose start crawls at F_max = 1 and bounces at F_max = 1.35.
#define PODIA_TEN_FEET \
  "feet = 10\nspacing = 1.0\nmg = 1.5\ngamma = 50.0\ncx = 1.0\ncy = 1.0\ncb = 10.0\n" \
  "y0 = 1.0\nseed = 14\nt_end = 100.0\ndt = 0.01\nsample_dt = 0.05\n"

constexpr std::array<std::pair<std::string_view, std::string_view>, 7> kRuns = {{
    {"walker2",
     "# Two-foot walker (MODEL.md §3): a point mass on two feet, one pushing, one pulling.\n"
     "feet = 2\nspacing = 0.0\nfmax = 2.0\nmg = 1.0\ngamma = 10.0\ncx = 1.0\ncy = 1.0\n"
     "theta0 = [0.5235987755982988, -0.5235987755982988]\ny0 = 1.0\nt_end = 50.0\ndt = 0.01\n"
     "sample_dt = 0.05\n"},
    {"crawl", "# Crawl (MODEL.md §3): ten random feet, F_max = 1.\n" PODIA_TEN_FEET "fmax = 1.0\n"},
    {"bounce", "# Bounce (MODEL.md §3): the crawl's start, F_max = 1.35.\n" PODIA_TEN_FEET "fmax = 1.35\n"},
    {"wavy-fine", "# Crawl on y = 0.2 sin(2 pi x).\n" PODIA_TEN_FEET
                  "fmax = 1.0\nterrain = \"wavy\"\nwave_amplitude = 0.2\nwave_length = 1.0\n"},
    {"wavy-long", "# Crawl on y = 0.3 sin(2 pi x / 5).\n" PODIA_TEN_FEET
                  "fmax = 1.0\nterrain = \"wavy\"\nwave_amplitude = 0.3\nwave_length = 5.0\n"},
    {"stairs-wide", "# Crawl up stairs w = 5, h = 0.5, starting tilted to the slope.\n" PODIA_TEN_FEET
                    "fmax = 1.0\nterrain = \"stairs\"\nstair_width = 5.0\nstair_height = 0.5\n"},
    {"stairs-narrow", "# Crawl up stairs w = 1, h = 0.2 (the caption's height), tilted to the slope.\n" PODIA_TEN_FEET
                      "fmax = 1.0\nterrain = \"stairs\"\nstair_width = 1.0\nstair_height = 0.2\n"},
}};

#undef PODIA_TEN_FEET

}  // namespace

std::optional<std::string_view> run_preset(std::string_view name) {
  for (auto&& [n, text] : kRuns)
    if (n == name) return text;
  return std::nullopt;
}

std::vector<std::string_view> run_preset_names() {
  std::vector<std::string_view> out;
  for (auto&& [n, text] : kRuns) out.push_back(n);
  return out;
}

}  // namespace podia::presets
