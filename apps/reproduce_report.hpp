#pragma once
/// REPORT.md of `podia reproduce`: the claims table beside what podia measured, the figures,
/// the movies and podia's own studies. Writes text only; it runs nothing.
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "apps/reproduce_claims.hpp"

namespace podia {

struct ReportText {
  std::string markdown;
  std::array<int, 4> paper{};  ///< the paper's claims: agree, differ, inconclusive, not run
};

/// One open choice changed from the default, and the verdicts it gave (the quick study).
struct Variant {
  Variant(std::string n, std::string w, std::vector<std::string> s, int st = 0)
      : name(std::move(n)), what(std::move(w)), sets(std::move(s)), states(st) {}
  std::string name, what;
  std::vector<std::string> sets;  ///< applied to every run and sweep
  int states = 0;                 ///< initial states a cell instead of the quick study's (0: as it)
  Measurements got;
  double seconds = 0;
};

/// "## What each verdict rests on": every claim's verdict under each variant beside `base`
/// (the quick study at the defaults).
std::string sensitivity_section(const Measurements& base, const std::vector<Variant>& variants,
                                double seconds);

/// The report. `beyond`: the "Beyond the paper" section; `wall`: the report's seconds so far.
ReportText write_report(const std::filesystem::path& dir, const ReproduceArgs& a, const ReproduceSizes& Z,
                        const StudyResults& R, const Measurements& got, const std::string& beyond,
                        double wall);

}  // namespace podia
