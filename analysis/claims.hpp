#pragma once
// The claims podia reproduce tests, as data (docs/reproduce.md). Each claim names where the
// paper makes it, says it in podia's words, the measure podia computes, the statistic and the
// decision rule. podia's own expectations (its earlier measurements, docs/model.md §5) are a
// separate list, never the paper's.
//
// Decision on an estimate's interval [lo, hi] (Estimate in stats.hpp):
//   above a:       agrees if lo > a; differs if hi < a; else inconclusive
//   below a:       agrees if hi < a; differs if lo > a; else inconclusive
//   inside [a, b]: agrees if a <= lo and hi <= b; differs if hi < a or lo > b; else inconclusive
// The agreeing and differing regions never overlap (no margin between them: a margin would let
// an interval inside it agree while a wider one around it differs).
// A wider interval (fewer runs, `--quick`) can only move a verdict towards inconclusive: an
// interval containing a narrower one never has the opposite verdict (claims_test.cpp).
#include <span>
#include <string>
#include <string_view>

#include "analysis/stats.hpp"

namespace podia::analysis {

enum class Verdict { agrees, differs, inconclusive, not_run };
std::string_view to_string(Verdict v);

struct Decision {
  enum class Kind { above, below, inside } kind;
  double a, b;  ///< above/below: the decision point a (b = a); inside: [a, b]
  static constexpr Decision above(double a) { return {Kind::above, a, a}; }
  static constexpr Decision below(double a) { return {Kind::below, a, a}; }
  static constexpr Decision inside(double a, double b) { return {Kind::inside, a, b}; }
};

/// The verdict of `d` on `e` (rules above). A NaN value or bound is inconclusive.
Verdict decide(const Estimate& e, const Decision& d);
/// "> 0.5", "in [0.25, 0.45]", "> 0 (differs < 0.05)": the rule in words.
std::string describe(const Decision& d);

enum class Source { paper, podia };

/// One claim. `why_not` is set for a claim podia cannot test yet (its verdict is "not run").
struct ClaimSpec {
  std::string_view id;         ///< stable key, e.g. "fig9c.light_bounce_heavy_crawl"
  Source source;               ///< the paper's claim, or podia's own expectation (docs/model.md §5)
  std::string_view where;      ///< figure / section / movie
  std::string_view says;       ///< the claim, paraphrased
  std::string_view measure;    ///< what podia computes
  std::string_view statistic;  ///< estimate and interval
  Decision decision;           ///< on the statistic
  std::string_view why_not = {};
};

/// Every claim of the paper's text and captions, in the paper's order, then podia's own.
std::span<const ClaimSpec> claims();
/// The claim with this id, or nullptr.
const ClaimSpec* find_claim(std::string_view id);

}  // namespace podia::analysis
