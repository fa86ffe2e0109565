// podia_accuracy: t = 100 statistics of the crawl and bounce presets (mean speed over [80, 100],
// mean height, mean order parameter p) against a converged reference (podia, located events,
// dt = 1e-4), for podia located, podia step-end and the Odeint peer at several dt. Every
// statistic comes from analysis::RunAccumulator, fed the same way for podia and for the peer.
//
//   podia_accuracy [--quick]      (--quick: skip the dt = 1e-4 peer run)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "analysis/run_measures.hpp"
#include "bench/bench_common.hpp"
#include "bench/odeint_peer.hpp"
#include "ensemble/engine.hpp"
#include "ensemble/simulate.hpp"

using namespace podia;

namespace {

struct Stats {
  double speed, height, p, seconds;
  bool stable;
};

analysis::Windows windows() {
  analysis::Windows w;
  w.sample_dt = 0.1;  // a whole number of steps at every dt below (2e-2 ... 1e-4)
  return w;
}

RunConfig config(const char* preset, double dt, bool locate) {
  RunConfig c = bench::crawl_config(10, preset);
  c.dt = dt;
  c.step.locate = locate;
  c.stiffness = StiffnessPolicy::off;  // run at the dt asked for (crawl: I / c_b = 0.012 < 2e-2)
  return c;
}

Stats finish(const analysis::RunMeasures& m, double seconds) {
  return {m.mean_speed, m.mean_height, m.mean_p, seconds, m.failure == analysis::Failure::none};
}

Stats run_podia(const char* preset, double dt, bool locate) {
  const RunConfig c = config(preset, dt, locate);
  EngineConfig e;
  e.feet = c.model.feet;
  e.terrain = c.terrain;
  e.step = c.step;
  e.dt = c.dt;
  e.t_end = 100;
  e.windows = windows();
  e.step.beta_max = e.rule.beta_max;
  EngineOptions opt;  // one run, scalar reference path, one thread
  analysis::RunMeasures out;
  const auto t0 = std::chrono::steady_clock::now();
  run_ensemble(e, opt, 0, 1,
               [&](std::int64_t) { return RunInput{c.model, initial_state(c, initial_angles(c, 0)), 0}; },
               [&](std::int64_t, std::span<const analysis::RunMeasures> m) { out = m[0]; });
  return finish(out, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

Stats run_peer(const char* preset, double dt) {
  const RunConfig c = config(preset, dt, false);
  const analysis::Windows w = windows();
  const analysis::Rule rule;
  analysis::RunAccumulator acc(c.model.feet, c.model.direction, w);
  const auto t0 = std::chrono::steady_clock::now();
  bench::OdeintPeer peer(c.model, initial_state(c, initial_angles(c, 0)), rule.beta_max);
  const long steps = std::lround(100.0 / dt), every = std::lround(w.sample_dt / dt);
  std::vector<double> theta(std::size_t(c.model.feet));
  auto sample = [&](double t) {
    for (int n = 0; n < c.model.feet; ++n) theta[std::size_t(n)] = peer.theta(n);
    const auto& s = peer.state();
    acc.sample(t, s[0], s[1], s[2], s[6], theta, peer.clearance());
  };
  sample(0);
  auto on_event = [&](double t, int n, EventKind k) { acc.event(t, n, k); };
  for (long i = 0; i < steps && peer.alive(); ++i) {
    peer.step(dt, on_event);
    if ((i + 1) % every == 0 && peer.alive()) sample(double(i + 1) * dt);
  }
  const analysis::Failure f = !peer.alive() ? (peer.failure() == fail_touch  ? analysis::Failure::touch
                                                : peer.failure() == fail_tilt ? analysis::Failure::tilt
                                                                              : analysis::Failure::nonfinite)
                                            : analysis::Failure::none;
  const analysis::RunMeasures m = acc.finish(f, peer.alive() ? std::nan("") : peer.fail_time(), rule);
  return finish(m, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

double rel(double a, double ref) { return std::abs(a - ref) / std::abs(ref); }

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  struct Row {
    std::string scheme;
    double dt;
  };
  const std::vector<Row> rows = {{"podia located", 2e-2}, {"podia located", 1e-2}, {"podia located", 5e-3},
                                 {"podia step-end", 1e-2}, {"podia step-end", 1e-3}, {"odeint peer", 1e-2},
                                 {"odeint peer", 1e-3},    {"odeint peer", 5e-4},
                                 {"odeint peer", 2e-4},    {"odeint peer", 1e-4}};
  for (const char* preset : {"crawl", "bounce"}) {
    const Stats ref = run_podia(preset, 1e-4, true);
    std::printf("\n%s: reference podia located dt = 1e-4: speed %.6f  height %.6f  p %.6f  (%s, %.2f s)\n", preset,
                ref.speed, ref.height, ref.p, ref.stable ? "stable" : "FAILED", ref.seconds);
    std::printf("| scheme | dt | steps | mean speed | err | mean height | err | mean p | err | max err | wall s (1 run, scalar) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Row& r : rows) {
      if (quick && r.scheme == "odeint peer" && r.dt < 5e-4) continue;
      const bool peer = r.scheme == "odeint peer";
      const Stats s = peer ? run_peer(preset, r.dt) : run_podia(preset, r.dt, r.scheme == "podia located");
      const double es = rel(s.speed, ref.speed), eh = rel(s.height, ref.height), ep = rel(s.p, ref.p);
      const double emax = std::max(es, std::max(eh, ep));
      std::printf("| %s | %g | %ld | %.6f | %.2f%% | %.6f | %.2f%% | %.4f | %.2f%% | %s%.2f%% | %.3f |\n",
                  r.scheme.c_str(), r.dt, std::lround(100 / r.dt), s.speed, 100 * es, s.height, 100 * eh, s.p, 100 * ep,
                  s.stable ? "" : "FAILED ", 100 * emax, s.seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
