#pragma once
// Test support for the kernel tests: a scalar run driven by `podia::step` alone (no ensemble),
// and an observer that records events. Not physics: it only calls the kernels.
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "kernels/instance.hpp"
#include "kernels/stepper.hpp"

namespace podia::test {

struct Event {
  double t;
  int foot;
  EventKind kind;
};

/// Records the events of lane 0 of a scalar run.
struct Recorder {
  std::vector<Event> events;
  void on_event(bool m, int n, EventKind k, double t) {
    if (m) events.push_back({t, n, k});
  }
};

inline LaneParams<double> params_of(const Model& m) {
  const Model* mp = &m;
  return load_params<double>(&mp);
}

/// The feet of a hand-built batch, with their amplitudes (foot_amplitudes) brought in line with
/// the att, mode and fmax just written: what prime_events does before a run.
inline Feet<double> feet_of(const LaneParams<double>& p, BatchStorage<double>& b) {
  const Feet<double> f = b.view();
  for (int n = 0; n < b.feet; ++n) foot_amplitudes(p, n, f);
  return f;
}

/// A scalar run of `steps` steps of dt from `state` (at its time t); `each` sees the state after every step.
struct ScalarRun {
  Model model;
  Terrain terrain = FlatTerrain{};
  StepConfig cfg{};
  Instance state;
  Recorder rec;

  void run(double dt, std::int64_t steps, const std::function<void(const Instance&)>& each = {}) {
    BatchStorage<double> b(model.feet);
    pack(b, 0, state);
    const double t0 = state.t;  // a run may continue an earlier one
    const LaneParams<double> p = params_of(model);
    std::visit(
        [&](const auto& ter) {
          const Feet<double> f = b.view();
          const EventScratch<double> ev = b.scratch();
          prime_events(p, b.feet, f, ter, b.lanes, ev);
          for (std::int64_t i = 0; i < steps; ++i) {
            step(p, b.feet, f, ter, cfg, b.lanes, ev, dt, t0 + double(i + 1) * dt, rec);
            if (each) {
              unpack(b, 0, state);
              each(state);
            }
            if (b.lanes.alive < 0.5) break;
          }
        },
        terrain);
    unpack(b, 0, state);
  }
};

}  // namespace podia::test
