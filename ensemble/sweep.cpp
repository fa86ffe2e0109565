#include "ensemble/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ensemble/simulate.hpp"
#include "kernels/random.hpp"

namespace podia {

SweepSpec parse_sweep(const toml::table& doc, const std::string& base_dir) {
  SweepSpec s;
  static_cast<SweepConfig&>(s) = parse_sweep_config(doc, base_dir);
  if (s.groups() > 1) {
    s.group_engines.reserve(std::size_t(s.groups()));
    for (std::int64_t g = 0; g < s.groups(); ++g) {
      const CellConfig c = s.cell(s.first_cell_of_group(g));
      s.group_engines.push_back(engine_config(c.run, c.windows, c.rule));
    }
  }
  return s;
}

RunInput SweepSpec::make(std::int64_t run) const {
  const std::int64_t cell_index = run / states;
  const std::int64_t state = run % states;
  // Consecutive runs share a cell: resolve it once per cell and thread.
  thread_local std::uint64_t cached_id = 0;
  thread_local std::int64_t cached_cell = -1;
  thread_local CellConfig cached;
  if (cached_id != id || cached_cell != cell_index) {
    cached = cell(cell_index);
    cached_id = id;
    cached_cell = cell_index;
  }
  RunConfig c = cached.run;
  const double level = cached.level;
  std::vector<double> theta;
  if (!state_theta.empty()) {
    theta = state_theta[std::size_t(state)];
    if (!state_y0.empty()) c.y0 = state_y0[std::size_t(state)];
  } else {
    // grid: state k is the k-th draw; Monte Carlo: every run perturbs the base start (draw 0)
    theta = initial_angles(c, perturb == Perturb::none ? std::uint64_t(state) : 0);
  }
  const std::uint64_t key = std::uint64_t(run);
  if (perturb == Perturb::theta0) {
    const double theta_max = std::numbers::pi / 3, lim = std::numbers::pi / 2 - 0.05;
    for (std::size_t n = 0; n < theta.size(); ++n)
      theta[n] = std::clamp(
          theta[n] + level * theta_max * random::normal(c.seed, key, random::theta_noise, n), -lim, lim);
  } else if (perturb == Perturb::fmax) {
    for (std::size_t n = 0; n < c.fmax.size(); ++n)
      c.fmax[n] =
          std::max(0.0, c.fmax[n] * (1.0 + level * random::normal(c.seed, key, random::fmax_noise, n)));
  }
  RunInput in;
  in.model = c.model;
  in.initial = initial_instance(c.model, make_terrain(c), c.y0, c.beta0, theta, c.fmax);
  in.refine = stiffness_refinement(c);
  if (!group_engines.empty()) in.engine = &group_engines[std::size_t(group_of(cell_index))];
  return in;
}

analysis::Windows default_windows(double t_end) {
  return resolve_windows(nullptr, t_end, analysis::Windows{}.sample_dt);
}

EngineConfig engine_config(const RunConfig& c, const analysis::Windows& w, const analysis::Rule& r) {
  EngineConfig e;
  e.feet = c.model.feet;
  e.terrain = make_terrain(c);
  e.step = step_config(c, r);
  e.dt = c.dt;
  e.t_end = c.t_end;
  e.windows = w;
  e.windows.sample_dt = c.sample_dt;
  e.rule = r;
  return e;
}

EngineConfig SweepSpec::engine() const { return engine_config(base, windows, rule); }

}  // namespace podia
