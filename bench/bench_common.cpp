#include "bench/bench_common.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <string_view>

#include "ensemble/simulate.hpp"
#include "kernels/stepper.hpp"
#include "presets/presets.hpp"

namespace podia::bench {

RunConfig crawl_config(int feet, const char* preset) {
  // Two crawl-weight feet cannot hold the body up (every start touches down within a few
  // steps): N = 2 is the paper's two-foot walker instead.
  if (feet == 2 && std::string_view(preset) == "crawl") preset = "walker2";
  toml::table t = parse_toml(*presets::run_preset(preset), preset);
  t.insert_or_assign("feet", feet);
  return resolve_run(t);
}

RunConfig asterias_config(int feet) {
  toml::table t = parse_toml(*presets::run_preset("asterias"), "asterias");
  t.insert_or_assign("feet", feet);
  t.insert_or_assign("spacing", 10.0 / feet);
  t.insert_or_assign("kp", 10.0 / feet);
  return resolve_run(t);
}

namespace {

/// Integrates one instance on the scalar path from its state to t_end; false if it failed.
bool advance_scalar(const RunConfig& c, Instance& s, double t_end) {
  BatchStorage<double> b(c.model.feet);
  pack(b, 0, s);
  const Model* mp = &c.model;
  const LaneParams<double> p = load_params<double>(&mp);
  const Feet<double> f = b.view();
  const EventScratch<double> ev = b.scratch();
  const FlatTerrain ter;
  NoObserver obs;
  prime_events(p, b.feet, f, ter, b.lanes, ev);
  const double t0 = s.t;
  const long steps = std::lround((t_end - t0) / kDt);
  for (long i = 0; i < steps && b.lanes.alive > 0.5; ++i)
    step(p, b.feet, f, ter, step_config(c, analysis::Rule{}), b.lanes, ev, kDt, t0 + double(i + 1) * kDt,
         obs);
  unpack(b, 0, s);
  return b.lanes.alive > 0.5;
}

}  // namespace

namespace {

std::vector<Instance> choose_warm(const RunConfig& c) {
  std::vector<Instance> good, any;
  for (std::uint64_t run = 0; run < 64 && int(good.size()) < kMaxLanes; ++run) {
    Instance s = initial_state(c, initial_angles(c, run));
    if (!advance_scalar(c, s, kWarmFrom)) continue;
    Instance probe = s;
    if (advance_scalar(c, probe, kWarmTo))
      good.push_back(s);
    else if (any.size() < std::size_t(kMaxLanes))
      any.push_back(s);
  }
  // Too few stable starts (large N): fill with starts that live to kWarmFrom at least;
  // the timed loop restarts a batch whenever one of its lanes fails.
  for (std::size_t i = 0; int(good.size()) < kMaxLanes && i < any.size(); ++i) good.push_back(any[i]);
  if (good.empty()) good.push_back(initial_state(c, initial_angles(c, 0)));
  for (std::size_t i = 0; good.size() < std::size_t(kMaxLanes); ++i) good.push_back(good[i]);
  return good;
}

const std::vector<Instance>& cached(int feet, bool asterias) {
  static std::mutex mu;
  static std::map<std::pair<int, bool>, std::vector<Instance>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find({feet, asterias});
  if (it != cache.end()) return it->second;
  return cache
      .emplace(std::pair{feet, asterias}, choose_warm(asterias ? asterias_config(feet) : crawl_config(feet)))
      .first->second;
}

}  // namespace

const std::vector<Instance>& warm_states(int feet) { return cached(feet, false); }

const std::vector<Instance>& asterias_warm_states(int feet) { return cached(feet, true); }

}  // namespace podia::bench
