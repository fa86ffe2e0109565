#include "ensemble/simulate.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "ensemble/driver.hpp"
#include "kernels/foot.hpp"
#include "kernels/random.hpp"
#include "kernels/trig.hpp"

namespace podia {

std::vector<double> initial_angles(const RunConfig& c, std::uint64_t run) {
  if (c.theta0) return *c.theta0;
  std::vector<double> th(std::size_t(c.model.feet));
  const double theta_max = std::numbers::pi / 3;
  for (std::size_t n = 0; n < th.size(); ++n)
    th[n] = theta_max * (2.0 * random::uniform(c.seed, run, random::theta_draw, n) - 1.0);
  return th;
}

Instance initial_state(const RunConfig& c, const std::vector<double>& theta0) {
  return initial_instance(c.model, make_terrain(c), c.y0, c.beta0, theta0, c.fmax);
}

void sample_row(const Model& m, const Instance& s, double t, std::vector<double>& out) {
  const int N = m.feet;
  out.insert(out.end(), {t, s.body.x, s.body.y, s.body.beta, s.body.W});
  const std::size_t base = out.size();
  out.resize(base + 3 * std::size_t(N));
  const Model* mp = &m;
  const LaneParams<double> p = load_params<double>(&mp);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // theta_n as the ensemble's sampler takes it (kernels/foot_angle.hpp: the kernels' sincos and
  // podia::atan2), so a run's angles here and in a sweep are the same bits
  double sbeta, cbeta;
  sincos(s.body.beta, sbeta, cbeta);
  for (int n = 0; n < N; ++n) {
    const double dn = foot_offset(n, N, p);
    const double theta = podia::atan2(s.gx[n] - (s.body.x + dn * cbeta), (s.body.y + dn * sbeta) - s.gy[n]);
    const double px = s.body.x + m.offset(n) * std::cos(s.body.beta);
    const double py = s.body.y + m.offset(n) * std::sin(s.body.beta);
    const double vx = px - s.gx[n], vy = py - s.gy[n];
    const double l = std::hypot(vx, vy);
    const bool att = s.att[n] > 0.5;
    out[base + n] = att ? theta : m.direction * m.dtheta;  // a detached foot hangs at its swing angle
    out[base + N + n] = att ? l : nan;
    out[base + 2 * N + n] = att ? active_force(l, s.mode[n], peak_force(s.fmax[n], s.mode[n], p), p) : 0.0;
  }
}

namespace {
struct Recorder {  // events.csv's events (a capped step is counted by the run's measures instead)
  std::vector<EventRecord>* events;
  void on_event(bool m, int n, EventKind k, double t) {
    if (m && k != EventKind::capped) events->push_back({t, n, k});
  }
};
}  // namespace

SimulateResult simulate(const RunConfig& c, std::uint64_t run, const analysis::Rule& rule,
                        const std::function<void(double t)>& on_sample) {
  SimulateResult r;
  r.feet = c.model.feet;
  r.theta0 = initial_angles(c, run);
  const Instance init = initial_state(c, r.theta0);
  r.refine = stiffness_refinement(c);
  r.dt_used = std::ldexp(c.dt, -r.refine);
  BatchStorage<double> b(c.model.feet);
  pack(b, 0, init);
  const Model* mp = &c.model;
  const LaneParams<double> p = load_params<double>(&mp);
  const Clock clock = make_clock(c.dt, c.t_end, c.sample_dt);
  Recorder rec{&r.events};
  for (int n = 0; n < c.model.feet; ++n) {  // the initial state, as events at t = 0
    if (init.att[n] > 0.5) {
      r.events.push_back({0.0, n, EventKind::attach});
      r.events.push_back({0.0, n, init.mode[n] > 0 ? EventKind::push : EventKind::pull});
    }
  }
  sample_row(c.model, init, 0.0, r.samples);
  Instance now;
  std::visit(
      [&](const auto& terrain) {
        run_batch(p, b, terrain, step_config(c, rule), clock, &r.refine, rec, [&](double t) {
          if (b.lanes.alive < 0.5 && b.lanes.fail_time < t) return;  // frozen: the record ends
          unpack(b, 0, now);
          sample_row(c.model, now, t, r.samples);
          if (on_sample) on_sample(t);
        });
      },
      make_terrain(c));
  unpack(b, 0, r.final);
  return r;
}

}  // namespace podia
