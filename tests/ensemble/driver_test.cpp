// ensemble/driver.hpp: run_batch. Convergence order of the fixed step with located and with
// step-end events (docs/model.md §6); SIMD lanes bit-identical to the scalar path, independent of
// lane position and of neighbours' stiffness refinement.
#include "ensemble/driver.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "analysis/stats.hpp"
#include "ensemble/simulate.hpp"
#include "support.hpp"

namespace podia {
namespace {

using test::preset_config;

// ---- convergence ------------------------------------------------------------------------

/// x and y of the walker at t = 0.5, 1, ..., 20.
std::vector<double> walker_xy(double dt, const std::string& events) {
  const RunConfig c = preset_config(
      "walker2", {"t_end=20", "sample_dt=0.5", "dt=" + std::to_string(dt), "events=\"" + events + "\""});
  EXPECT_EQ(c.dt, dt);
  const SimulateResult r = simulate(c);
  EXPECT_EQ(r.final.fail, 0.0);
  EXPECT_EQ(r.rows(), 41u);
  std::vector<double> xy;
  for (std::size_t i = 1; i < r.rows(); ++i) {
    xy.push_back(r.samples[i * r.columns() + 1]);
    xy.push_back(r.samples[i * r.columns() + 2]);
  }
  return xy;
}

/// max over samples of |dx| + |dy| (xy: x and y of each sample in turn).
double xy_error(const std::vector<double>& xy, const std::vector<double>& ref) {
  double err = 0;
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2)
    err = std::max(err, std::abs(xy[i] - ref[i]) + std::abs(xy[i + 1] - ref[i + 1]));
  return err;
}

/// Least-squares slope of ly against lx (analysis/stats.hpp's line fit).
double ls_slope(const std::vector<double>& lx, const std::vector<double>& ly) {
  return analysis::regression_slope(lx, ly, 0.95).value;
}

/// Least-squares slope of log(error) against log(dt), error = max over samples of |dx| + |dy|.
double convergence_slope(const std::string& events, const std::vector<double>& ref) {
  const std::vector<double> dts = {0.02, 0.01, 0.005, 0.0025};
  std::vector<double> lx, ly;
  for (double dt : dts) {
    const double err = xy_error(walker_xy(dt, events), ref);
    std::printf("  %-9s dt = %-7g error = %.4g\n", events.c_str(), dt, err);
    lx.push_back(std::log(dt));
    ly.push_back(std::log(err));
  }
  return ls_slope(lx, ly);
}

TEST(Convergence, LocatedEventsBeatStepEndWhichIsFirstOrder) {
  // The walker to t = 20 (12 strokes, each a detach + reattach and a push/pull switch), against a
  // located-event run at dt = 5e-5; error = max over 40 samples of |dx| + |dy|.
  // Why t = 20 and not 10: Phi's kinks (l = l_min, the peak, l_max) are not events, so each
  // crossing leaves an O(J h^2) error, J = F_max / Delta = 20, whose size and sign depend on where
  // the kink falls inside its step. Single halvings then gain anywhere from 1x to 10x (here
  // dt 0.005 -> 0.0025 gains 1.3x at t = 20, nothing at t = 10), and with only 6 strokes the
  // four-point slope is 1.3-1.6 depending on the sampling; over 12 strokes it is about 1.9.
  // That was RK4 with kinks ignored; the default (etd4, kinks located) reads 3.6 here (the
  // order test below).
  const std::vector<double> ref = walker_xy(5e-5, "located");
  const double located = convergence_slope("located", ref);
  const double step_end = convergence_slope("step-end", ref);
  std::printf("convergence slopes: located %.3f, step-end %.3f\n", located, step_end);
  EXPECT_GE(located, 1.7);
  EXPECT_LT(step_end, 1.5);
  EXPECT_GT(step_end, 0.5);  // it does converge
}

/// x and y of the walker at t = 0.2, 0.4, ..., 10 with the given run keys.
std::vector<double> walker_xy10(double dt, const std::vector<std::string>& keys) {
  const RunConfig c = preset_config("walker2", {"t_end=10", "sample_dt=0.2", "dt=" + std::to_string(dt),
                                                "stiffness=\"off\"", keys[0], keys[1]});
  const SimulateResult r = simulate(c);
  EXPECT_EQ(r.final.fail, 0.0);
  std::vector<double> xy;
  for (std::size_t i = 1; i < r.rows(); ++i) {
    xy.push_back(r.samples[i * r.columns() + 1]);
    xy.push_back(r.samples[i * r.columns() + 2]);
  }
  return xy;
}

TEST(Convergence, Etd4WithKinksLocatedIsFourthOrderOnTheWalker) {
  // The walker to t = 10, error = max over 50 samples of |dx| + |dy| against dt = 0.000625
  // (the same keys). With Phi's kinks located every sub-step is smooth and the errors fall
  // steadily, at the scheme's fourth order; stepped across (kinks ignored) they do not.
  const std::vector<double> dts = {0.04, 0.02, 0.01, 0.005, 0.0025};
  auto slope = [&](const std::vector<std::string>& keys, bool* monotone) {
    const std::vector<double> ref = walker_xy10(0.000625, keys);
    std::vector<double> lx, ly;
    *monotone = true;
    for (double dt : dts) {
      const double err = xy_error(walker_xy10(dt, keys), ref);
      std::printf("  %s %s dt = %-7g error = %.4g\n", keys[0].c_str(), keys[1].c_str(), dt, err);
      if (!ly.empty() && !(std::log(err) < ly.back())) *monotone = false;
      lx.push_back(std::log(dt));
      ly.push_back(std::log(err));
    }
    return ls_slope(lx, ly);
  };
  bool mono = false, mono_rk4 = false;
  const double located = slope({"scheme=\"etd4\"", "kinks=\"located\""}, &mono);
  const double rk4_located = slope({"scheme=\"rk4\"", "kinks=\"located\""}, &mono_rk4);
  std::printf("slopes: etd4 + kinks located %.3f, rk4 + kinks located %.3f\n", located, rk4_located);
  EXPECT_GE(located, 3.0);
  EXPECT_TRUE(mono);
  EXPECT_GE(rk4_located, 3.0);  // the walker is not stiff (lambda h <= 0.4): both are fourth order
}

// ---- SIMD lanes against the scalar path ---------------------------------------------------

/// What one instance's run leaves: every sample of the body, the final instance, its events.
struct LaneRecord {
  std::vector<double> samples;  // t, x, y, beta, vx, vy, w, W, then per foot gx, gy, mode, att
  Instance final;
  std::vector<EventRecord> events;
};

/// Per-lane event recorder: a lane's events go to its own list.
template <class T>
struct LaneRecorder {
  std::vector<LaneRecord>* out;
  const std::vector<int>* slot;  // lane -> instance (-1: padding)
  template <class M>
  void on_event(const M& m, int n, EventKind k, const T& t) {
    for (std::size_t i = 0; i < lane::width<T>; ++i) {
      const bool on = lane::get(lane::select(m, T(1), T(0)), i) > 0.5;
      if (on && (*slot)[i] >= 0)
        (*out)[std::size_t((*slot)[i])].events.push_back({double(lane::get(t, i)), n, k});
    }
  }
};

struct Case {
  std::vector<Model> models;
  std::vector<Instance> inits;
  std::vector<int> refine;
  Terrain terrain;
  StepConfig step;
  Clock clock;
};

/// A batch of crawl-like instances (feet, terrain from `preset`) differing in seed, F_max, mg.
/// `sample_dt` and `t_end` as TOML text (any value: dense output).
Case make_case(const std::string& preset, int count, double t_end, bool light_first = false,
               const std::string& sample_dt = "0.5", const std::string& t_end_text = "") {
  Case c;
  for (int i = 0; i < count; ++i) {
    const bool light = light_first && i == 0;
    const RunConfig rc =
        preset_config(preset, {"t_end=" + (t_end_text.empty() ? std::to_string(t_end) : t_end_text),
                               "sample_dt=" + sample_dt, "seed=" + std::to_string(3 + 5 * i),
                               "fmax=" + std::to_string(0.85 + 0.04 * i),
                               "mg=" + std::to_string(light ? 0.5 : 1.5 + 0.1 * i),
                               // only rk4 refines a light star (etd4 takes the damping exactly)
                               light_first ? "scheme=\"rk4\"" : "scheme=\"etd4\""});
    c.models.push_back(rc.model);
    c.inits.push_back(initial_state(rc, initial_angles(rc, 0)));
    c.refine.push_back(stiffness_refinement(rc));
    c.terrain = make_terrain(rc);
    c.step = step_config(rc, analysis::Rule{});
    c.clock = make_clock(rc.dt, rc.t_end, rc.sample_dt);
  }
  return c;
}

void record_sample(LaneRecord& r, const Instance& s, double t) {
  r.samples.insert(r.samples.end(),
                   {t, s.body.x, s.body.y, s.body.beta, s.body.vx, s.body.vy, s.body.w, s.body.W});
  for (std::size_t n = 0; n < s.gx.size(); ++n)
    r.samples.insert(r.samples.end(), {s.gx[n], s.gy[n], s.mode[n], s.att[n]});
}

/// Runs instances `order[0..]` through run_batch on lane type T, W at a time; the last batch
/// is padded by repeating its first instance. Results are returned by instance index.
template <class T>
std::vector<LaneRecord> run_lanes(const Case& c, const std::vector<int>& order) {
  constexpr std::size_t W = lane::width<T>;
  const int feet = c.models.front().feet;
  std::vector<LaneRecord> out(c.models.size());
  for (std::size_t start = 0; start < order.size(); start += W) {
    std::vector<int> slot(W, -1);
    std::vector<int> idx(W);
    for (std::size_t i = 0; i < W; ++i) {
      const bool real = start + i < order.size();
      idx[i] = order[real ? start + i : start];
      if (real) slot[i] = idx[i];
    }
    BatchStorage<T> b(feet);
    const Model* mp[W];
    int refine[W];
    for (std::size_t i = 0; i < W; ++i) {
      pack(b, i, c.inits[std::size_t(idx[i])]);
      mp[i] = &c.models[std::size_t(idx[i])];
      refine[i] = c.refine[std::size_t(idx[i])];
    }
    const LaneParams<T> p = load_params<T>(mp);
    LaneRecorder<T> rec{&out, &slot};
    Instance now;
    std::visit(
        [&](const auto& ter) {
          run_batch(p, b, ter, c.step, c.clock, refine, rec, [&](const double* t, const bool* which) {
            for (std::size_t i = 0; i < W; ++i) {  // each lane reaches its sample times on its own round
              if (slot[i] < 0 || !which[i]) continue;
              unpack(b, i, now);
              record_sample(out[std::size_t(slot[i])], now, t[i]);
            }
          });
        },
        c.terrain);
    for (std::size_t i = 0; i < W; ++i)
      if (slot[i] >= 0) unpack(b, i, out[std::size_t(slot[i])].final);
  }
  return out;
}

std::vector<int> identity(std::size_t n) {
  std::vector<int> o(n);
  for (std::size_t i = 0; i < n; ++i) o[i] = int(i);
  return o;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// Counts values that differ in any bit between two records; also the largest relative difference.
std::size_t differences(const LaneRecord& a, const LaneRecord& b, double& worst_rel) {
  std::size_t d = 0;
  auto cmp = [&](double x, double y) {
    if (same_bits(x, y) || (std::isnan(x) && std::isnan(y))) return;
    ++d;
    worst_rel = std::max(worst_rel, std::abs(x - y) / std::max(1.0, std::abs(y)));
  };
  if (a.samples.size() != b.samples.size()) return 1000000;
  for (std::size_t i = 0; i < a.samples.size(); ++i) cmp(a.samples[i], b.samples[i]);
  const Instance &s = a.final, &q = b.final;
  for (auto [x, y] : {std::pair{s.body.x, q.body.x},
                      {s.body.y, q.body.y},
                      {s.body.beta, q.body.beta},
                      {s.body.vx, q.body.vx},
                      {s.body.vy, q.body.vy},
                      {s.body.w, q.body.w},
                      {s.body.W, q.body.W},
                      {s.t, q.t},
                      {s.alive, q.alive},
                      {s.fail, q.fail},
                      {s.fail_time, q.fail_time}})
    cmp(x, y);
  for (std::size_t n = 0; n < s.gx.size(); ++n) {
    cmp(s.gx[n], q.gx[n]);
    cmp(s.gy[n], q.gy[n]);
    cmp(s.mode[n], q.mode[n]);
    cmp(s.att[n], q.att[n]);
    cmp(s.ready[n], q.ready[n]);
  }
  if (a.events.size() != b.events.size()) return d + 1000000;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    cmp(a.events[i].t, b.events[i].t);
    d += a.events[i].foot != b.events[i].foot || a.events[i].kind != b.events[i].kind;
  }
  return d;
}

/// Every instance of `lanes` against the same instance alone on `scalar`.
void expect_identical(const std::vector<LaneRecord>& lanes, const std::vector<LaneRecord>& scalar,
                      const char* what) {
  ASSERT_EQ(lanes.size(), scalar.size());
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    double worst = 0;
    const std::size_t d = differences(lanes[i], scalar[i], worst);
    EXPECT_EQ(d, 0u) << what << ": instance " << i << " differs in " << d << " values, worst relative "
                     << worst;
    EXPECT_LT(worst, 1e-12) << what << ": instance " << i;
  }
}

using DoubleDefault = xsimd::batch<double>;
using DoubleSse2 = xsimd::batch<double, xsimd::sse2>;
using FloatDefault = xsimd::batch<float>;
using FloatSse2 = xsimd::batch<float, xsimd::sse2>;

TEST(Simd, CrawlLanesAreBitIdenticalToScalar) {
  // 13 instances: not a multiple of 2, 4 or 8 lanes, so the last batch is padded.
  const Case c = make_case("crawl", 13, 20.0);
  for (int j : c.refine) ASSERT_EQ(j, 0);
  const std::vector<int> order = identity(13);
  const std::vector<LaneRecord> scalar = run_lanes<double>(c, order);
  int events = 0, failed = 0;
  for (const LaneRecord& r : scalar) {
    events += int(r.events.size());
    failed += r.final.fail != 0;
  }
  std::printf("13 crawl instances to t = 20: %d events, %d failed; lanes: double %zu/%zu, float %zu/%zu\n",
              events, failed, DoubleDefault::size, DoubleSse2::size, FloatDefault::size, FloatSse2::size);
  ASSERT_GT(events, 13 * 20);
  expect_identical(run_lanes<DoubleDefault>(c, order), scalar, "batch<double>");
  expect_identical(run_lanes<DoubleSse2>(c, order), scalar, "batch<double, sse2>");
  const std::vector<LaneRecord> fscalar = run_lanes<float>(c, order);
  expect_identical(run_lanes<FloatDefault>(c, order), fscalar, "batch<float>");
  expect_identical(run_lanes<FloatSse2>(c, order), fscalar, "batch<float, sse2>");
  // float is a different computation: it must differ from double somewhere (the test can tell)
  double worst = 0;
  EXPECT_GT(differences(fscalar[0], scalar[0], worst), 0u);
}

TEST(Simd, WavyLanesAreBitIdenticalToScalar) {
  // The wavy ray's advancement loop stops lane by lane: a lane's result must not depend on the others.
  const Case c = make_case("wavy-fine", 7, 10.0);
  const std::vector<int> order = identity(7);
  const std::vector<LaneRecord> scalar = run_lanes<double>(c, order);
  expect_identical(run_lanes<DoubleDefault>(c, order), scalar, "wavy batch<double>");
  expect_identical(run_lanes<FloatDefault>(c, order), run_lanes<float>(c, order), "wavy batch<float>");
}

TEST(Simd, LanesWithFiniteGripLimitsAreBitIdenticalToScalar) {
  // Adhesion and friction limits mixed lane by lane (some lanes without either): the let-go
  // events, the landing check and the lanes without limits are each lane's own.
  Case c = make_case("crawl", 11, 20.0);
  for (std::size_t i = 0; i < c.models.size(); ++i) {
    c.models[i].adhesion = i % 3 == 0 ? 0.0 : 0.3 + 0.02 * double(i);
    c.models[i].friction = i % 4 == 1 ? 0.0 : 0.8 + 0.05 * double(i);
  }
  const std::vector<int> order = identity(11);
  const std::vector<LaneRecord> scalar = run_lanes<double>(c, order);
  int adhesion = 0, friction = 0;
  for (const LaneRecord& r : scalar)
    for (const auto& e : r.events) {
      adhesion += e.kind == EventKind::adhesion;
      friction += e.kind == EventKind::friction;
    }
  std::printf("11 crawl instances with grip limits to t = 20: %d adhesion, %d friction let-go's\n", adhesion,
              friction);
  EXPECT_GT(adhesion, 0);
  EXPECT_GT(friction, 0);
  expect_identical(run_lanes<DoubleDefault>(c, order), scalar, "grip batch<double>");
  expect_identical(run_lanes<DoubleSse2>(c, order), scalar, "grip batch<double, sse2>");
  const std::vector<LaneRecord> fscalar = run_lanes<float>(c, order);
  expect_identical(run_lanes<FloatDefault>(c, order), fscalar, "grip batch<float>");
  expect_identical(run_lanes<FloatSse2>(c, order), fscalar, "grip batch<float, sse2>");
  expect_identical(run_lanes<DoubleDefault>(c, {5, 2, 9, 0, 10, 1, 7, 3, 8, 4, 6}), scalar, "grip shuffled");
}

TEST(Simd, ResultsDoNotDependOnLanePosition) {
  const Case c = make_case("crawl", 7, 10.0);
  const std::vector<LaneRecord> base = run_lanes<DoubleDefault>(c, identity(7));
  const std::vector<int> reversed = {6, 5, 4, 3, 2, 1, 0}, shuffled = {3, 0, 6, 2, 5, 1, 4};
  expect_identical(run_lanes<DoubleDefault>(c, reversed), base, "reversed");
  expect_identical(run_lanes<DoubleDefault>(c, shuffled), base, "shuffled");
  expect_identical(run_lanes<FloatDefault>(c, shuffled), run_lanes<FloatDefault>(c, identity(7)),
                   "float shuffled");
}

TEST(Simd, MixedStiffnessRefinementMatchesEachInstanceAlone) {
  // Instance 0 is a light star (mg = 0.5: bound 0.004, j = 2, dt / 4) beside ordinary crawls (j = 0),
  // all with scheme rk4, whose bound is the damping's.
  const Case c = make_case("crawl", 5, 10.0, true);
  ASSERT_EQ(c.refine[0], 2);
  for (std::size_t i = 1; i < c.refine.size(); ++i) ASSERT_EQ(c.refine[i], 0);
  for (const std::vector<int>& order :
       {identity(5), std::vector<int>{1, 0, 2, 3, 4}, std::vector<int>{4, 3, 2, 1, 0}}) {
    const std::vector<LaneRecord> scalar = run_lanes<double>(c, order);
    expect_identical(run_lanes<DoubleDefault>(c, order), scalar, "mixed refinement, double");
    expect_identical(run_lanes<FloatDefault>(c, order), run_lanes<float>(c, order),
                     "mixed refinement, float");
  }
  // The scalar driver alone is simulate(): the light star's lane equals its own simulate() run.
  const RunConfig rc = preset_config("crawl", {"t_end=10", "sample_dt=0.5", "seed=3",
                                               "fmax=" + std::to_string(0.85), "mg=0.5", "scheme=\"rk4\""});
  const SimulateResult r = simulate(rc);
  const std::vector<LaneRecord> lanes = run_lanes<DoubleDefault>(c, identity(5));
  EXPECT_EQ(r.refine, 2);
  EXPECT_TRUE(same_bits(r.final.body.x, lanes[0].final.body.x))
      << r.final.body.x << " vs " << lanes[0].final.body.x;
  EXPECT_TRUE(same_bits(r.final.body.y, lanes[0].final.body.y));
}

// ---- dense output ---------------------------------------------------------------------------

/// One scalar run through run_batch: every sample's time and instance, and the events.
struct DenseRun {
  std::vector<double> t;
  std::vector<Instance> at;
  std::vector<EventRecord> events;
  Instance final;
};

DenseRun dense_run(const RunConfig& rc) {
  DenseRun out;
  const Instance init = initial_state(rc, initial_angles(rc, 0));
  BatchStorage<double> b(rc.model.feet);
  pack(b, 0, init);
  const Model* mp = &rc.model;
  const LaneParams<double> p = load_params<double>(&mp);
  const int refine = stiffness_refinement(rc.model, rc.dt, rc.stiffness, rc.stiffness_factor);
  std::vector<LaneRecord> rec(1);
  const std::vector<int> slot = {0};
  LaneRecorder<double> obs{&rec, &slot};
  std::visit(
      [&](const auto& ter) {
        run_batch(p, b, ter, step_config(rc, analysis::Rule{}), make_clock(rc.dt, rc.t_end, rc.sample_dt),
                  &refine, obs, [&](double t) {
                    out.t.push_back(t);
                    out.at.emplace_back();
                    unpack(b, 0, out.at.back());
                  });
      },
      make_terrain(rc));
  unpack(b, 0, out.final);
  out.events = rec[0].events;
  return out;
}

/// The body's rates at state s with the feet of instance `feet_of` (the model's equations).
Body<double> rates_at(const RunConfig& rc, const Instance& feet_of, const Body<double>& s) {
  BatchStorage<double> b(rc.model.feet);
  pack(b, 0, feet_of);
  const Model* mp = &rc.model;
  const LaneParams<double> p = load_params<double>(&mp);
  const Feet<double> f = b.view();
  for (int n = 0; n < rc.model.feet; ++n) foot_amplitudes(p, n, f);
  return body_rates(p, rc.model.feet, f, s);
}

TEST(Dense, ASampleInsideAStepIsTheStepsHermiteInterpolant) {
  // walker2 at dt = 0.02 sampled every 0.005 (a quarter step): the samples inside a step without
  // events are the cubic Hermite of the step's two ends and their rates; the same run sampled
  // at every step's end gives those ends (sampling does not move the step grid).
  // kinks ignored: a located kink (not an events.csv event) would split the step in two; steps
  // on the grid (after_event = grid), so that the steps are the samples' k 0.02
  const std::initializer_list<std::string> base = {"t_end=6", "dt=0.02", "kinks=\"ignored\"",
                                                   "after_event=\"grid\""};
  RunConfig ends_cfg = preset_config("walker2", base), dense_cfg = ends_cfg;
  ends_cfg.sample_dt = 0.02;
  dense_cfg.sample_dt = 0.005;
  ASSERT_EQ(make_clock(0.02, 6, 0.02).sample_every, 1);
  ASSERT_EQ(make_clock(0.02, 6, 0.005).sample_every, 0);  // dense
  const DenseRun ends = dense_run(ends_cfg), dense = dense_run(dense_cfg);
  ASSERT_EQ(ends.t.size(), 300u);
  ASSERT_EQ(dense.t.size(), 1200u);
  for (std::size_t k = 0; k < dense.t.size(); ++k) ASSERT_EQ(dense.t[k], double(k + 1) * 0.005);  // exactly
  // the trajectory is the same bits whatever the sampling
  EXPECT_TRUE(same_bits(dense.final.body.x, ends.final.body.x));
  EXPECT_TRUE(same_bits(dense.final.body.vy, ends.final.body.vy));
  EXPECT_EQ(dense.final.t, ends.final.t);
  ASSERT_EQ(dense.events.size(), ends.events.size());
  for (std::size_t i = 0; i < ends.events.size(); ++i)
    EXPECT_TRUE(same_bits(dense.events[i].t, ends.events[i].t));
  int checked = 0;
  const Instance init = initial_state(ends_cfg, initial_angles(ends_cfg, 0));
  for (std::size_t n = 0; n < ends.t.size(); ++n) {
    const Instance& a = n == 0 ? init : ends.at[n - 1];
    const Instance& e = ends.at[n];
    const double t0 = double(n) * 0.02, h = 0.02;
    bool event_inside = false;
    for (const EventRecord& ev : ends.events)
      event_inside = event_inside || (ev.t > t0 - 1e-12 && ev.t <= t0 + h + 1e-12);
    if (event_inside) continue;
    const Body<double> k0 = rates_at(ends_cfg, a, a.body), k1 = rates_at(ends_cfg, a, e.body);
    for (int q = 1; q < 4; ++q) {  // the three samples strictly inside the step
      const std::size_t k = 4 * n + std::size_t(q) - 1;
      const double t = dense.t[k];
      ASSERT_GT(t, t0);
      ASSERT_LT(t, t0 + h);
      const Body<double> want = hermite_state(a.body, k0, e.body, k1, h, (t - t0) / h);
      const Body<double>& got = dense.at[k].body;
      for (auto [g, w] : {std::pair{got.x, want.x},
                          {got.y, want.y},
                          {got.beta, want.beta},
                          {got.vx, want.vx},
                          {got.vy, want.vy},
                          {got.W, want.W}})
        EXPECT_NEAR(g, w, 1e-12 * std::max(1.0, std::abs(w))) << "t = " << t;
      ++checked;
    }
    // the sample at the step's end is the step's end state
    EXPECT_NEAR(dense.at[4 * n + 3].body.x, e.body.x, 1e-12);
    EXPECT_NEAR(dense.at[4 * n + 3].body.y, e.body.y, 1e-12);
  }
  std::printf("%d interior samples checked against the Hermite interpolant\n", checked);
  EXPECT_GT(checked, 300);
}

TEST(Dense, InterpolatedSamplesAreAsAccurateAsStepEnds) {
  // walker2 at dt = 0.02 sampled every 0.01 (every other sample falls mid-step) against a run at
  // dt = 0.00125 (16 steps a sample): the interpolant's error is O(dt^4), far below the steps'
  // own O(dt^2), so mid-step samples are no worse than step-end ones.
  RunConfig coarse = preset_config("walker2", {"t_end=10", "dt=0.02"});
  coarse.sample_dt = 0.01;
  RunConfig fine = coarse;
  fine.dt = 0.00125;
  const DenseRun c = dense_run(coarse), f = dense_run(fine);
  ASSERT_EQ(c.t.size(), f.t.size());
  double mid = 0, end = 0;
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    const double e = std::abs(c.at[k].body.x - f.at[k].body.x) + std::abs(c.at[k].body.y - f.at[k].body.y);
    (k % 2 == 0 ? mid : end) = std::max(k % 2 == 0 ? mid : end, e);  // k = 0 is t = 0.01: mid-step
  }
  std::printf("max error at mid-step samples %.3g, at step ends %.3g\n", mid, end);
  EXPECT_GT(end, 0);
  EXPECT_LT(mid, 2 * end);
}

TEST(Dense, ARunWhoseEndIsNotAWholeStepEndsAtTEnd) {
  // t_end = 1.005 with dt = 0.01: 100 steps and a half step ending at 1.005 exactly
  const RunConfig rc = preset_config("walker2", {"t_end=1.005", "dt=0.01", "sample_dt=0.0335"});
  const Clock clock = make_clock(rc.dt, rc.t_end, rc.sample_dt);
  EXPECT_FALSE(clock.whole_end);
  EXPECT_EQ(clock.steps, 100);
  EXPECT_EQ(clock.samples, 30);  // 30 x 0.0335 = 1.005: the last sample is the end state
  const DenseRun r = dense_run(rc);
  EXPECT_EQ(r.final.t, 1.005);
  ASSERT_EQ(r.t.size(), 30u);
  EXPECT_EQ(r.t.back(), 30 * 0.0335);
  EXPECT_TRUE(same_bits(r.at.back().body.x, r.final.body.x));
  // simulate() agrees, row for row (t = 0 and the 30 samples)
  const SimulateResult s = simulate(rc);
  EXPECT_EQ(s.rows(), 31u);
  EXPECT_EQ(s.final.t, 1.005);
  EXPECT_TRUE(same_bits(s.final.body.x, r.final.body.x));
  // sample_dt a multiple of dt but t_end not: samples k 0.05 <= t_end, none past it
  EXPECT_EQ(make_clock(0.01, 1.043, 0.05).sample_every, 0);
  const SimulateResult m = simulate(preset_config("walker2", {"t_end=1.043", "dt=0.01", "sample_dt=0.05"}));
  ASSERT_EQ(m.rows(), 21u);
  EXPECT_EQ(m.samples[20 * m.columns()], 20 * 0.05);
  EXPECT_EQ(m.final.t, 1.043);
  // the half step is integrated: the run ends beyond where 100 whole steps end
  const DenseRun whole = dense_run(preset_config("walker2", {"t_end=1", "dt=0.01", "sample_dt=0.05"}));
  EXPECT_NE(whole.final.body.x, r.final.body.x);
}

TEST(Dense, SimdLanesAreBitIdenticalToScalarAtAnySampleTime) {
  // sample_dt = 0.037 (no multiple of dt) and t_end = 10.005 (not a whole step), with a light star
  // (j = 2: its 4002 quarter steps end at t_end) beside ordinary crawls (a half last step)
  const Case c = make_case("crawl", 7, 0, true, "0.037", "10.005");
  ASSERT_EQ(c.clock.sample_every, 0);
  ASSERT_FALSE(c.clock.whole_end);
  ASSERT_EQ(c.refine[0], 2);
  for (const std::vector<int>& order : {identity(7), std::vector<int>{3, 0, 6, 2, 5, 1, 4}}) {
    const std::vector<LaneRecord> scalar = run_lanes<double>(c, order);
    ASSERT_EQ(scalar[1].samples.size(), 270u * (8 + 4 * 10));  // floor(10.005 / 0.037) samples
    EXPECT_EQ(scalar[1].final.t, 10.005);
    expect_identical(run_lanes<DoubleDefault>(c, order), scalar, "dense, batch<double>");
    expect_identical(run_lanes<DoubleSse2>(c, order), scalar, "dense, batch<double, sse2>");
    expect_identical(run_lanes<FloatDefault>(c, order), run_lanes<float>(c, order), "dense, batch<float>");
  }
}

}  // namespace
}  // namespace podia
