#pragma once
/// The claims of `podia reproduce` measured from the studies' typed outcomes
/// (apps/reproduce_study.hpp). The claims themselves (what each says, its statistic and its
/// rule) are analysis/claims.cpp's table; here each group of claims says which studies it reads
/// and measures its claims from them. The report (apps/reproduce_report.hpp) writes them out.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/stats.hpp"
#include "apps/reproduce_study.hpp"

namespace podia {

/// One estimate and the numbers behind it, in words.
struct Estimated {
  analysis::Estimate e;
  std::string text;
};

/// What podia measured for one claim: on the ensemble (random starts in every cell, the
/// report's main verdict) and, for the phase planes, on the paper's protocol too (its one start
/// in every cell: "In all cases the initial condition is the same as in Fig. 4").
struct Measured {
  analysis::Estimate e;
  std::string text;  ///< the numbers behind the estimate, in words
  std::optional<Estimated> paper;
};
using Measurements = std::map<std::string, Measured>;

/// Where a group's measurements go: checks each id against the claims table and the group's
/// own list, and draws each claim's bootstrap from its own seeded stream.
class ClaimBook {
 public:
  ClaimBook(const ReproduceSizes& Z, Measurements& out) : Z_(Z), out_(out) {}
  void open(const std::vector<std::string_view>& allowed) { allowed_ = &allowed; }
  /// From here on put() records the paper's protocol (true) or the ensemble (false).
  void paper_protocol(bool on) { paper_ = on; }
  bool paper_protocol() const { return paper_; }
  void put(const std::string& id, const analysis::Estimate& e, std::string text);
  double level() const { return Z_.level; }
  int replicates() const { return Z_.replicates; }
  /// A percentile bootstrap of `stat` over `groups`, seeded by the claim's id.
  analysis::Estimate boot(const std::string& id, const std::vector<std::vector<double>>& groups,
                          const std::function<double(const std::vector<std::vector<double>>&)>& stat) const;

 private:
  const ReproduceSizes& Z_;
  Measurements& out_;
  const std::vector<std::string_view>* allowed_ = nullptr;
  bool paper_ = false;
};

/// A claim's bootstrap seed: its id hashed (FNV-1a), so each claim draws its own stream.
std::uint64_t claim_seed(std::string_view id);

/// One group of claims: the studies it reads (run presets, "stand", sweep folders,
/// "boundary-mg-fmax") and the claims it measures.
struct ClaimGroup {
  std::string_view name;
  std::vector<std::string_view> reads;
  std::vector<std::string_view> claims;
  void (*measure)(const StudyResults&, ClaimBook&);
};
const std::vector<ClaimGroup>& claim_groups();

/// Every group's claims measured from `R`.
Measurements measure_claims(const StudyResults& R, const ReproduceSizes& Z);

}  // namespace podia
