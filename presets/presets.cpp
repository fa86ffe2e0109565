#include "presets/presets.hpp"

#include <array>
#include <utility>

namespace podia::presets {
namespace {

// The ten-foot cases share mg = 1.5, gamma = 50 and one seeded random start (docs/model.md §3);
// the seed is one whose start crawls at F_max = 1 and bounces at F_max = 1.35.
#define PODIA_TEN_FEET                                                                \
  "feet = 10\nspacing = 1.0\nmg = 1.5\ngamma = 50.0\ncx = 1.0\ncy = 1.0\ncb = 10.0\n" \
  "y0 = 1.0\nseed = 14\nt_end = 100.0\ndt = 0.01\nsample_dt = 0.05\n"

constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kRuns = {{
    {"walker2",
     "# Two-foot walker (docs/model.md §3): a point mass on two feet, one pushing, one pulling.\n"
     "feet = 2\nspacing = 0.0\nfmax = 2.0\nmg = 1.0\ngamma = 10.0\ncx = 1.0\ncy = 1.0\n"
     "theta0 = [0.5235987755982988, -0.5235987755982988]\ny0 = 1.0\nt_end = 50.0\ndt = 0.01\n"
     "sample_dt = 0.05\n"},
    {"crawl", "# Crawl (docs/model.md §3): ten random feet, F_max = 1.\n" PODIA_TEN_FEET "fmax = 1.0\n"},
    {"bounce",
     "# Bounce (docs/model.md §3): the crawl's start, F_max = 1.35.\n" PODIA_TEN_FEET "fmax = 1.35\n"},
    {"wavy-fine", "# Crawl on y = 0.2 sin(2 pi x).\n" PODIA_TEN_FEET
                  "fmax = 1.0\nterrain = \"wavy\"\nwave_amplitude = 0.2\nwave_length = 1.0\n"},
    {"wavy-long", "# Crawl on y = 0.3 sin(2 pi x / 5).\n" PODIA_TEN_FEET
                  "fmax = 1.0\nterrain = \"wavy\"\nwave_amplitude = 0.3\nwave_length = 5.0\n"},
    {"stairs-wide", "# Crawl up stairs w = 5, h = 0.5, starting tilted to the slope.\n" PODIA_TEN_FEET
                    "fmax = 1.0\nterrain = \"stairs\"\nstair_width = 5.0\nstair_height = 0.5\n"},
    {"stairs-narrow",
     "# Crawl up stairs w = 1, h = 0.2 (the caption's height), tilted to the slope.\n" PODIA_TEN_FEET
     "fmax = 1.0\nterrain = \"stairs\"\nstair_width = 1.0\nstair_height = 0.2\n"},
    {"asterias",
     "# Asterias rubens (the paper's Table 1): N = 1000 feet on the crawl's body (D = 10, so d = 0.01),\n"
     "# force per foot weight / (0.1 N), passive stiffness scaled by 10 / N (docs/model.md §7).\n"
     "feet = 1000\nspacing = 0.01\nbody_length = 10.0\nmg = 1.5\ngamma = 50.0\ncx = 1.0\ncy = 1.0\ncb = "
     "10.0\n"
     "# A thousand feet have tens of events a step at dt = 0.01: every one located (max_events).\n"
     "kp = 0.01\nfmax_share = 0.1\ny0 = 1.0\nseed = 14\nt_end = 100.0\ndt = 0.01\nsample_dt = 0.05\n"
     "max_events = 1000\n"},
}};

#undef PODIA_TEN_FEET

// Sweeps (docs/model.md §3). The phase planes run K = 8 initial states per cell, because crawl and
// bounce are both stable and which one a run reaches depends on its start (docs/model.md §5). Their
// default grids are coarse enough for the README's main job; `--set` refines them.
constexpr std::array<std::pair<std::string_view, std::string_view>, 9> kSweeps = {{
    {"robust-ic",
     "# Robustness to the initial state: the crawl start, theta_n(0) perturbed with std\n"
     "# 0 .. 0.5 theta_max, 20 runs a level, t = 100.\n"
     "[model]\npreset = \"crawl\"\n[perturb]\ntheta0_std = {from = 0.0, to = 0.5, steps = 6}\nruns = 20\n"},
    {"robust-fmax",
     "# Robustness to F_max: per-foot F_max ~ Normal(1, s), s = 0 .. 0.5, 20 runs a level.\n"
     "[model]\npreset = \"crawl\"\n[perturb]\nfmax_std = {from = 0.0, to = 0.5, steps = 6}\nruns = 20\n"},
    {"phase-mg-fmax",
     "# (mg, F_max) at gamma = 50: unstable / crawl / bounce / unstable; F_max up to 3.\n"
     "[model]\npreset = \"crawl\"\ngamma = 50.0\n[sweep]\nmg = {from = 0.5, to = 3.0, steps = 11}\n"
     "fmax = {from = 0.2, to = 3.2, steps = 16}\ninitial_states = 8\n"},
    {"phase-gamma-fmax",
     "# (gamma, F_max) at mg = 2.\n"
     "[model]\npreset = \"crawl\"\nmg = 2.0\n[sweep]\ngamma = {from = 10.0, to = 100.0, steps = 10}\n"
     "fmax = {from = 0.2, to = 3.2, steps = 16}\ninitial_states = 8\n"},
    {"phase-gamma-mg",
     "# (gamma, mg) at F_max = 1.5.\n"
     "[model]\npreset = \"crawl\"\nfmax = 1.5\n[sweep]\ngamma = {from = 10.0, to = 100.0, steps = 10}\n"
     "mg = {from = 0.5, to = 3.0, steps = 11}\ninitial_states = 8\n"},
    {"incline-bias",
     "# Beyond the paper: substrate angle alpha (0 flat .. 90 a wall) x push/pull bias b, the crawl\n"
     "# start at F_max = 2 (the crawl's F_max = 1 climbs no slope above 30 degrees at any bias),\n"
     "# 8 starts a cell: failure, speed, gait and the push / pull work (docs/model.md §7).\n"
     "[model]\npreset = \"crawl\"\nfmax = 2.0\n[sweep]\nincline = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0]\n"
     "bias = [-0.6, -0.45, -0.3, -0.15, 0.0, 0.3]\ninitial_states = 8\n"},
    {"rough",
     "# Beyond the paper: seeded rough ground (correlation length 1) of growing RMS height, at the\n"
     "# crawl (F_max = 1) and the bounce (F_max = 1.35) start, 8 starts a cell.\n"
     "[model]\npreset = \"crawl\"\nterrain = \"rough\"\nrough_length = 1.0\n[sweep]\n"
     "rough_rms = [0.0, 0.05, 0.1, 0.15, 0.2]\nfmax = [1.0, 1.35]\ninitial_states = 8\n"},
    {"adhesion",
     "# Beyond the paper: the crawl start on a vertical wall (incline = 90) with the bias that climbs\n"
     "# walls best in incline-bias (b = -0.45), adhesion limit x F_max, 8 starts a cell: the smallest\n"
     "# adhesion that lets it climb at each F_max (docs/model.md §7). F_max 2 .. 2.6: where the wall\n"
     "# is climbed with no limit (3-5 of 8 starts; below 2 at most 1 of 8). Friction stays off.\n"
     "[model]\npreset = \"crawl\"\nincline = 90.0\nbias = -0.45\n[sweep]\n"
     "adhesion = [2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 8.0]\nfmax = [2.0, 2.2, 2.4, 2.6]\ninitial_states = 8\n"},
    {"many-feet",
     "# Beyond the paper: many feet under the asterias scaling rule (F_max = mg / (0.1 N), k_p = 10 / N,\n"
     "# d = 10 / N, D = 10), random starts of the crawl's seed, t = 100. The foot count is one value per\n"
     "# sweep, so this is N = 10; podia reproduce runs N = 10, 30, 100, 300, 1000 with\n"
     "# --set feet=N --set spacing=10/N --set kp=10/N (4 starts each).\n"
     "# Many feet have many events a step: every one located (max_events = 1000).\n"
     "[model]\npreset = \"crawl\"\nfeet = 10\nspacing = 1.0\nbody_length = 10.0\nkp = 1.0\nfmax_share = 0.1\n"
     "max_events = 1000\n"
     "[sweep]\ninitial_states = 4\n"},
}};

// Boundaries (podia boundary) of the three phase planes: the inner axis's steps are the coarse
// scan (0.3 apart on F_max), bisected to [boundary] resolution; 16 starts a probe.
constexpr std::array<std::pair<std::string_view, std::string_view>, 4> kBoundaries = {{
    {"boundary-fmax",
     "# Where does the crawl case stop crawling? F_max limits and the transition at mg = 1.5.\n"
     "[model]\npreset = \"crawl\"\n[sweep]\nfmax = {from = 0.2, to = 3.2, steps = 11}\ninitial_states = 16\n"
     "[boundary]\nresolution = 0.01\n"},
    {"boundary-mg-fmax",
     "# (mg, F_max) at gamma = 50: the F_max limits and the transition at 100 values of mg.\n"
     "[model]\npreset = \"crawl\"\ngamma = 50.0\n[sweep]\nmg = {from = 0.5, to = 3.0, steps = 100}\n"
     "fmax = {from = 0.2, to = 3.2, steps = 11}\ninitial_states = 16\n[boundary]\nresolution = 0.01\n"},
    {"boundary-gamma-fmax",
     "# (gamma, F_max) at mg = 2.\n"
     "[model]\npreset = \"crawl\"\nmg = 2.0\n[sweep]\ngamma = {from = 10.0, to = 100.0, steps = 46}\n"
     "fmax = {from = 0.2, to = 3.2, steps = 11}\ninitial_states = 16\n[boundary]\nresolution = 0.01\n"},
    {"boundary-gamma-mg",
     "# (gamma, mg) at F_max = 1.5: the mg limits at each gamma.\n"
     "[model]\npreset = \"crawl\"\nfmax = 1.5\n[sweep]\ngamma = {from = 10.0, to = 100.0, steps = 46}\n"
     "mg = {from = 0.5, to = 3.0, steps = 11}\ninitial_states = 16\n[boundary]\nresolution = 0.01\n"},
}};

}  // namespace

std::optional<std::string_view> boundary_preset(std::string_view name) {
  for (auto&& [n, text] : kBoundaries)
    if (n == name) return text;
  return std::nullopt;
}

std::vector<std::string_view> boundary_preset_names() {
  std::vector<std::string_view> out;
  for (auto&& [n, text] : kBoundaries) out.push_back(n);
  return out;
}

std::optional<std::string_view> sweep_preset(std::string_view name) {
  for (auto&& [n, text] : kSweeps)
    if (n == name) return text;
  return std::nullopt;
}

std::vector<std::string_view> sweep_preset_names() {
  std::vector<std::string_view> out;
  for (auto&& [n, text] : kSweeps) out.push_back(n);
  return out;
}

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

std::string joined(const std::vector<std::string_view>& names) {
  std::string out;
  for (const std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

}  // namespace podia::presets
