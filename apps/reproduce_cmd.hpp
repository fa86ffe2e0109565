#pragma once
#include <string>

namespace podia {

struct ReproduceArgs {
  std::string out;
  bool quick = false;  ///< coarse grids and few runs: minutes, not the full study
  int threads = 0;
};

/// `podia reproduce`: every case of MODEL.md §3, each figure beside the paper's claim and the
/// number podia measured, in DIR/REPORT.md.
int run_reproduce(const ReproduceArgs& a);

}  // namespace podia
