// Where does this star stop crawling? The F_max limits of stable motion and the crawl/bounce
// transition of one configuration, through the podia library (a 1-axis boundary search).
//   limits [--mg MG] [--states K] [--t-end T] [--resolution R]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <podia/podia.hpp>
#include <string>

int main(int argc, char** argv) {
  podia::api::BoundaryOptions o;
  o.preset = "boundary-fmax";  // the crawl case, F_max over 0.2-3.2
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--mg")
      o.set.push_back("mg=" + value);
    else if (flag == "--states")
      o.set.push_back("sweep.initial_states=" + value);
    else if (flag == "--t-end")
      o.set.push_back("t_end=" + value);
    else if (flag == "--resolution")
      o.set.push_back("boundary.resolution=" + value);
  }
  try {
    const podia::api::BoundaryResult r = podia::api::boundary(o);
    std::printf("%lld runs (a grid at this resolution: %lld)\n", (long long)r.runs, (long long)r.grid_runs);
    for (const podia::api::Crossing& c : r.crossings) {
      if (std::isnan(c.estimate))
        std::printf("  %-16s %s\n", c.kind.c_str(), c.note.c_str());
      else
        std::printf("  %-16s %s = %.3f  [%.3f, %.3f]\n", c.kind.c_str(), r.inner.c_str(), c.estimate, c.lo,
                    c.hi);
    }
  } catch (const podia::api::InvalidInput& e) {
    std::fprintf(stderr, "limits: %s\n", e.what());
    return 2;
  }
  return 0;
}
