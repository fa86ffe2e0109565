// podia_accuracy: t = 100 statistics of the crawl and bounce presets (mean speed over [80, 100],
// mean height, mean order parameter p) against a converged reference (podia, located events,
// dt = 1e-4), for podia located, podia step-end and the Odeint peer at several dt. Every
// statistic comes from analysis::RunAccumulator, fed the same way for podia and for the peer.
// First, equal accuracy measured over 8 starts of each preset (`equal_accuracy`): the largest
// dt at which every start is within 1% of its own reference, for podia and for the peer, and
// the wall time per run of each at its dt (about 30 s). Then the single-start tables.
//
//   podia_accuracy [--quick]      (--quick: no equal-accuracy search, no dt = 1e-4 peer run)
//   podia_accuracy --schemes      the same 1% search for podia's schemes only: etd4 with kinks
//                                 located (the default) against rk4 with kinks ignored (the
//                                 old scheme), each start against the etd4 dt = 1e-4 reference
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

/// The scheme podia runs under (the defaults unless `--schemes` changes them).
Scheme g_scheme = Scheme::etd4;
KinksMode g_kinks = KinksMode::located;

RunConfig config(const char* preset, double dt, bool locate) {
  RunConfig c = bench::crawl_config(10, preset);
  c.dt = dt;
  c.scheme = g_scheme;
  c.kinks = g_kinks;
  c.events = locate ? EventsMode::located : EventsMode::step_end;
  c.stiffness = StiffnessPolicy::off;  // run at the dt asked for (crawl: I / c_b = 0.012 < 2e-2)
  return c;
}

Stats finish(const analysis::RunMeasures& m, double seconds) {
  return {m.mean_speed, m.mean_height, m.mean_p, seconds, m.failure == analysis::Failure::none};
}

EngineConfig engine_config(const RunConfig& c) {
  EngineConfig e;
  e.feet = c.model.feet;
  e.terrain = make_terrain(c);
  e.step = step_config(c, e.rule);
  e.dt = c.dt;
  e.t_end = 100;
  e.windows = windows();
  return e;
}

/// Runs [first, first + count) of a preset (run k starts from initial_angles(c, k)), one
/// thread, on `isa`; their measures in run order and the wall seconds of the whole call.
std::vector<analysis::RunMeasures> run_podia_runs(const char* preset, double dt, bool locate, Isa isa,
                                                  std::int64_t first, std::int64_t count, double* seconds) {
  const RunConfig c = config(preset, dt, locate);
  EngineOptions opt;
  opt.isa = isa;
  std::vector<analysis::RunMeasures> out(static_cast<std::size_t>(count));
  const auto t0 = std::chrono::steady_clock::now();
  run_ensemble(
      engine_config(c), opt, first, count,
      [&](std::int64_t run) {
        return RunInput{c.model, initial_state(c, initial_angles(c, std::uint64_t(run))), 0};
      },
      [&](std::int64_t r0, std::span<const analysis::RunMeasures> m) {
        for (std::size_t i = 0; i < m.size(); ++i) out[std::size_t(r0 - first) + i] = m[i];
      });
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// One run (run 0 unless told), scalar reference path, one thread.
Stats run_podia(const char* preset, double dt, bool locate, std::int64_t run = 0) {
  double seconds = 0;
  const auto m = run_podia_runs(preset, dt, locate, Isa::scalar, run, 1, &seconds);
  return finish(m[0], seconds);
}

Stats run_peer(const char* preset, double dt, std::uint64_t run = 0) {
  const RunConfig c = config(preset, dt, false);
  const analysis::Windows w = windows();
  const analysis::Rule rule;
  analysis::RunAccumulator acc(c.model.feet, c.model.direction, w);
  const auto t0 = std::chrono::steady_clock::now();
  bench::OdeintPeer peer(c.model, initial_state(c, initial_angles(c, run)), rule.beta_max);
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

/// The largest relative error of the three statistics.
double max_err(const Stats& s, const Stats& ref) {
  return std::max(rel(s.speed, ref.speed), std::max(rel(s.height, ref.height), rel(s.p, ref.p)));
}

/// Equal accuracy over several starts, measured. Runs 0 .. kCheck-1 of the preset, each
/// against its own reference (podia located, dt = 1e-4; a start counts only where dt = 5e-5
/// agrees with it to 0.1%). For podia and for the peer, the largest dt of a ladder at which
/// every counted start is within 1% (max error of the three statistics); then wall seconds
/// per run at those dt: podia scalar and the widest ISA (double, 1 thread, kTime runs in one
/// ensemble), the peer over the kCheck runs one at a time.
void equal_accuracy(const char* preset) {
  constexpr int kCheck = 8, kTime = 64;
  const std::vector<double> podia_dts = {2e-2, 1e-2, 5e-3, 2e-3}, peer_dts = {1e-3, 5e-4, 2e-4, 1e-4};
  std::vector<Stats> refs;
  std::vector<int> counted;
  for (int k = 0; k < kCheck; ++k) {
    const Stats ref = run_podia(preset, 1e-4, true, k), ref2 = run_podia(preset, 5e-5, true, k);
    refs.push_back(ref);
    const bool ok = ref.stable && ref2.stable && max_err(ref2, ref) < 1e-3;
    std::printf("  %s start %d: reference speed %.6f height %.6f p %.4f; dt 5e-5 vs 1e-4: %.4f%%%s\n", preset,
                k, ref.speed, ref.height, ref.p, 100 * max_err(ref2, ref), ok ? "" : " (excluded)");
    if (ok) counted.push_back(k);
  }
  // the largest dt of the ladder with every counted start within 1% (0 if none)
  auto search = [&](const char* who, const std::vector<double>& dts, auto&& run) {
    for (double dt : dts) {
      double worst = 0, seconds = 0;
      int worst_k = -1;
      for (int k : counted) {
        const Stats s = run(dt, k);
        seconds += s.seconds;
        const double e = s.stable ? max_err(s, refs[std::size_t(k)]) : INFINITY;
        if (e > worst) worst = e, worst_k = k;
      }
      std::printf("  %s %s dt %g: max err %.3f%% (start %d)\n", preset, who, dt, 100 * worst, worst_k);
      if (worst <= 0.01) return std::pair{dt, seconds / double(counted.size())};
    }
    return std::pair{0.0, 0.0};
  };
  [[maybe_unused]] const auto [dt_podia, podia_check_s] =
      search("podia located", podia_dts, [&](double dt, int k) { return run_podia(preset, dt, true, k); });
  const auto [dt_peer, peer_run_s] = search(
      "odeint peer", peer_dts, [&](double dt, int k) { return run_peer(preset, dt, std::uint64_t(k)); });
  if (dt_podia == 0 || dt_peer == 0) {
    std::printf("%s: no dt of a ladder reaches 1%% on the %zu counted starts\n", preset, counted.size());
    return;
  }
  std::printf(
      "| preset | starts counted | podia located dt | peer dt | peer / run | podia scalar / run | "
      "podia SIMD double / run | peer / podia scalar | peer / podia SIMD "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  const Isa wide = best_isa();
  double s_scalar = 0, s_wide = 0;
  run_podia_runs(preset, dt_podia, true, Isa::scalar, 0, kTime, &s_scalar);
  run_podia_runs(preset, dt_podia, true, wide, 0, kTime, &s_wide);
  const double per_scalar = s_scalar / kTime, per_wide = s_wide / kTime;
  std::printf("| %s | %zu of %d | %g | %g | %.2f ms | %.3f ms | %s %.4f ms | **%.0fx** | **%.0fx** |\n",
              preset, counted.size(), kCheck, dt_podia, dt_peer, 1e3 * peer_run_s, 1e3 * per_scalar,
              to_string(wide).c_str(), 1e3 * per_wide, peer_run_s / per_scalar, peer_run_s / per_wide);
  std::fflush(stdout);
}

/// The largest dt of a ladder at which every start of `preset` is within 1% of its reference
/// (etd4, kinks located, dt = 1e-4), for etd4 + kinks located and for rk4 + kinks ignored.
void scheme_accuracy(const char* preset) {
  constexpr int kCheck = 8;
  const std::vector<double> dts = {4e-2, 2e-2, 1e-2, 5e-3, 2e-3, 1e-3};
  std::vector<Stats> refs;
  for (int k = 0; k < kCheck; ++k) refs.push_back(run_podia(preset, 1e-4, true, k));
  struct Variant {
    const char* name;
    Scheme scheme;
    KinksMode kinks;
  };
  for (const Variant v : {Variant{"etd4 kinks located", Scheme::etd4, KinksMode::located},
                          Variant{"rk4 kinks ignored", Scheme::rk4, KinksMode::ignored}}) {
    g_scheme = v.scheme;
    g_kinks = v.kinks;
    double best = 0;
    for (double dt : dts) {
      double worst = 0;
      int worst_k = -1;
      for (int k = 0; k < kCheck; ++k) {
        if (!refs[std::size_t(k)].stable) continue;
        const Stats s = run_podia(preset, dt, true, k);
        const double e = s.stable ? max_err(s, refs[std::size_t(k)]) : INFINITY;
        if (e > worst) worst = e, worst_k = k;
      }
      std::printf("  %s %s dt %g: max err %.3f%% (start %d)\n", preset, v.name, dt, 100 * worst, worst_k);
      std::fflush(stdout);
      if (worst <= 0.01 && best == 0) best = dt;
    }
    std::printf("%s %s: largest dt with all starts within 1%%: %g\n", preset, v.name, best);
  }
  g_scheme = Scheme::etd4;
  g_kinks = KinksMode::located;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--schemes") == 0) {
    for (const char* preset : {"crawl", "bounce"}) scheme_accuracy(preset);
    return 0;
  }
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  struct Row {
    std::string scheme;
    double dt;
  };
  const std::vector<Row> rows = {{"podia located", 2e-2},  {"podia located", 1e-2},  {"podia located", 5e-3},
                                 {"podia step-end", 1e-2}, {"podia step-end", 1e-3}, {"odeint peer", 1e-2},
                                 {"odeint peer", 1e-3},    {"odeint peer", 5e-4},    {"odeint peer", 2e-4},
                                 {"odeint peer", 1e-4}};
  if (!quick)
    std::printf(
        "Equal accuracy, measured: the largest dt with every counted start within 1%% of its reference;\n"
        "wall time per run at that dt, 1 thread\n");
  if (!quick)
    for (const char* preset : {"crawl", "bounce"}) equal_accuracy(preset);
  for (const char* preset : {"crawl", "bounce"}) {
    const Stats ref = run_podia(preset, 1e-4, true);
    std::printf("\n%s: reference podia located dt = 1e-4: speed %.6f  height %.6f  p %.6f  (%s, %.2f s)\n",
                preset, ref.speed, ref.height, ref.p, ref.stable ? "stable" : "FAILED", ref.seconds);
    std::printf(
        "| scheme | dt | steps | mean speed | err | mean height | err | mean p | err | max err | wall s (1 "
        "run, scalar) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Row& r : rows) {
      if (quick && r.scheme == "odeint peer" && r.dt < 5e-4) continue;
      const bool peer = r.scheme == "odeint peer";
      const Stats s = peer ? run_peer(preset, r.dt) : run_podia(preset, r.dt, r.scheme == "podia located");
      const double es = rel(s.speed, ref.speed), eh = rel(s.height, ref.height), ep = rel(s.p, ref.p);
      const double emax = std::max(es, std::max(eh, ep));
      std::printf("| %s | %g | %ld | %.6f | %.2f%% | %.6f | %.2f%% | %.4f | %.2f%% | %s%.2f%% | %.3f |\n",
                  r.scheme.c_str(), r.dt, std::lround(100 / r.dt), s.speed, 100 * es, s.height, 100 * eh, s.p,
                  100 * ep, s.stable ? "" : "FAILED ", 100 * emax, s.seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
