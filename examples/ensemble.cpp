// An ensemble through the podia library: the crawl preset at F_max = 1 and 1.35, K initial
// states each (the k-th draw from the seed), and what fraction of each crawls or bounces.
//   ensemble [--states K] [--t-end T]
#include <cstdio>
#include <cstring>
#include <podia/podia.hpp>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  int states = 8;
  double t_end = 100;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--states"))
      states = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--t-end"))
      t_end = std::stod(argv[i + 1]);
  }
  podia::api::SweepOptions o;
  std::ostringstream config;  // the TOML a sweep file would hold
  config << "[model]\npreset = \"crawl\"\nt_end = " << t_end << "\n"
         << "[sweep]\nfmax = [1.0, 1.35]\ninitial_states = " << states << "\n";
  o.config_text = config.str();
  try {
    const podia::api::SweepResult r = podia::api::sweep(o);
    std::printf("runs %lld cells %lld: %lld crawl, %lld bounce, %lld failed\n", (long long)r.runs,
                (long long)r.cells, (long long)r.crawl, (long long)r.bounce, (long long)r.failed);
    std::fputs(r.cells_csv.c_str(),
               stdout);  // cell,fmax,runs,fail_fraction,crawl_fraction,bounce_fraction,...
  } catch (const podia::api::InvalidInput& e) {
    std::fprintf(stderr, "ensemble: %s\n", e.what());
    return 2;
  }
  return 0;
}
