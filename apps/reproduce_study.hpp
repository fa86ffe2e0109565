#pragma once
/// The studies of `podia reproduce`, as data: what each runs (a preset and its `--set`s at the
/// report's sizes) and into which folder. `run_studies` runs them all and returns their typed
/// outcomes; the claims (apps/reproduce_claims.hpp) read those, never the files.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/driver.hpp"
#include "apps/reproduce_cmd.hpp"
#include "apps/stand_cmd.hpp"
#include "apps/sweep_cmd.hpp"
#include "study/boundary.hpp"

namespace podia {

/// One single run: a preset at the paper's start (its figure; its movie with --movies).
struct RunStudy {
  std::string_view preset;
  std::string_view movie;                   ///< the paper's supplemental movie it stands for, or empty
  std::string_view folder = {};             ///< DIR/runs/FOLDER (empty: the preset's name)
  std::vector<std::string_view> sets = {};  ///< `--set`s on top of the preset
  std::string name() const { return std::string(folder.empty() ? preset : folder); }
};
/// walker2, crawl, bounce, the wavy and the stair grounds (the narrow stairs at the caption's
/// h = 0.2 and at the text's 0.25).
const std::vector<RunStudy>& run_studies_list();

/// One sweep: `podia sweep --preset PRESET --set ...` into DIR/FOLDER.
struct SweepStudy {
  std::string_view folder, preset;
  std::vector<std::string> (*sets)(const ReproduceSizes&);
  bool phase_plane = false;  ///< a two-axis plane (the report links its five maps)
};
/// In the order they run: the random starts, the four robustness studies, the substrates, the
/// three phase planes.
const std::vector<SweepStudy>& sweep_studies();

/// One of the supplemental movies S6-S9: the bounce preset with `sets`, from a sweep's run.
struct RobustMovie {
  std::string paper, folder, what;
};

/// What the studies found, typed.
struct StudyResults {
  std::map<std::string, driver::RunOutput> runs;  ///< by name (RunStudy::name)
  StandOutcome stand;
  std::map<std::string, SweepOutcome> sweeps;  ///< by folder
  BoundaryResult boundary;                     ///< boundary-mg-fmax
  BoundaryResult boundary_paper;               ///< boundary-mg-fmax-paper: the paper's one start a probe
  std::vector<RobustMovie> robust_movies;      ///< S6-S9, when movies are made
  std::vector<std::pair<std::string, double>> spent;  ///< wall seconds, stage by stage

  const SweepOutcome& sweep(const std::string& folder) const { return sweeps.at(folder); }
  const driver::RunOutput& run(const std::string& preset) const { return runs.at(preset); }
};

/// Runs every study into `dir` (its subfolders replaced file by file, nothing else touched).
StudyResults run_studies(const std::filesystem::path& dir, const ReproduceArgs& a, const ReproduceSizes& Z);

}  // namespace podia
