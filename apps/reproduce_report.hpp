#pragma once
/// REPORT.md of `podia reproduce`: the claims table beside what podia measured, the figures,
/// the movies and podia's own studies. Writes text only; it runs nothing.
#include <array>
#include <filesystem>
#include <string>

#include "apps/reproduce_claims.hpp"

namespace podia {

struct ReportText {
  std::string markdown;
  std::array<int, 4> paper{};  ///< the paper's claims: agree, differ, inconclusive, not run
};

/// The report. `beyond`: the "Beyond the paper" section; `wall`: the report's seconds so far.
ReportText write_report(const std::filesystem::path& dir, const ReproduceArgs& a, const ReproduceSizes& Z,
                        const StudyResults& R, const Measurements& got, const std::string& beyond,
                        double wall);

}  // namespace podia
