// Tests of ensemble/sweep.hpp and ensemble/engine.hpp: expansion, determinism across threads,
// chunks and instruction sets, the poisoned lane, verdicts of the paper's cases.
#include "ensemble/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "analysis/run_measures.hpp"
#include "analysis/stats.hpp"
#include "ensemble/engine.hpp"

namespace podia {
namespace {

using analysis::RunMeasures;

SweepSpec small_grid(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"sweep.mg={from=1.0,to=2.0,steps=2}",
                                   "sweep.fmax=[0.4,1.0,1.35]",
                                   "sweep.initial_states=3",
                                   "model.t_end=30",
                                   "measure.metric_from=20",
                                   "measure.metric_to=30",
                                   "measure.spectrum_from=10",
                                   "measure.spectrum_to=30",
                                   "measure.stroke_from=10",
                                   "measure.stroke_to=30"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return parse_sweep(sweep_table("phase-mg-fmax", "", sets));
}

std::vector<RunMeasures> run_all(const SweepSpec& s, const EngineOptions& opt) {
  std::vector<RunMeasures> out;
  run_ensemble(
      s.engine(), opt, 0, s.runs(), [&](std::int64_t r) { return s.make(r); },
      [&](std::int64_t first, std::span<const RunMeasures> block) {
        EXPECT_EQ(first, std::int64_t(out.size()));  // blocks arrive in run order
        out.insert(out.end(), block.begin(), block.end());
      });
  return out;
}

/// Bitwise equality of every field (NaN equals NaN).
bool same(const RunMeasures& a, const RunMeasures& b) {
  auto eq = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return a.failure == b.failure && a.gait == b.gait && eq(a.failure_time, b.failure_time) &&
         eq(a.x_displacement, b.x_displacement) && eq(a.mean_speed, b.mean_speed) &&
         eq(a.mean_height, b.mean_height) && eq(a.max_abs_beta, b.max_abs_beta) &&
         eq(a.min_clearance, b.min_clearance) && eq(a.mean_p, b.mean_p) && eq(a.frequency, b.frequency) &&
         eq(a.y_std, b.y_std) && eq(a.cost_of_locomotion, b.cost_of_locomotion) &&
         eq(a.cost_of_transport, b.cost_of_transport) && eq(a.mean_stroke, b.mean_stroke) &&
         a.steps == b.steps && a.strokes == b.strokes && eq(a.push_work, b.push_work) &&
         eq(a.pull_work, b.pull_work) && eq(a.pull_fraction, b.pull_fraction) &&
         a.adhesion_detachments == b.adhesion_detachments &&
         a.friction_detachments == b.friction_detachments && eq(a.x_total, b.x_total);
}

TEST(Sweep, ExpandsGridCellMajorWithAxesInWrittenOrder) {
  const SweepSpec s = small_grid();
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].name, "mg");  // written first in the preset
  EXPECT_EQ(s.axes[1].name, "fmax");
  EXPECT_EQ(s.cells(), 6);
  EXPECT_EQ(s.runs(), 18);
  EXPECT_EQ(s.coords(0), (std::vector<double>{1.0, 0.4}));
  EXPECT_EQ(s.coords(4), (std::vector<double>{2.0, 1.0}));
  // run 13 = cell 4, state 1: mg = 2, every foot F_max = 1
  const RunInput in = s.make(13);
  EXPECT_EQ(in.model.mg, 2.0);
  for (double f : in.initial.fmax) EXPECT_EQ(f, 1.0);
  // every cell sees the same K starts: state 1 of cell 0 and of cell 4 share their angles
  const RunInput a = s.make(1), b = s.make(13);
  EXPECT_EQ(a.initial.gx, b.initial.gx);
  EXPECT_NE(s.make(0).initial.gx, a.initial.gx);
}

/// Every instruction set this CPU has, 1 and 2 threads, chunks of 1, 5 and 64: the sweep's runs
/// bit for bit equal to `base`.
void expect_same_on_every_engine(const SweepSpec& s, const std::vector<RunMeasures>& base) {
  std::vector<Isa> isas = {Isa::scalar, Isa::sse2};
  if (best_isa() == Isa::avx512 || best_isa() == Isa::avx2) isas.push_back(Isa::avx2);
  if (best_isa() == Isa::avx512) isas.push_back(Isa::avx512);
  for (Isa isa : isas)
    for (int threads : {1, 2})
      for (int chunk : {1, 5, 64}) {
        const auto got = run_all(s, EngineOptions{isa, Precision::f64, threads, chunk});
        ASSERT_EQ(got.size(), base.size());
        for (std::size_t i = 0; i < got.size(); ++i)
          EXPECT_TRUE(same(got[i], base[i]))
              << "run " << i << " isa " << to_string(isa) << " threads " << threads << " chunk " << chunk;
      }
}

TEST(Sweep, BitIdenticalForAnyThreadsChunkAndInstructionSet) {
  const SweepSpec s = small_grid();
  EngineOptions ref;
  ref.isa = Isa::scalar;
  ref.threads = 1;
  ref.chunk = 64;
  const auto base = run_all(s, ref);
  ASSERT_EQ(base.size(), std::size_t(s.runs()));
  expect_same_on_every_engine(s, base);
}

TEST(Sweep, TheSwitchRulesLanesAreBitIdenticalMixedInOneBatchOnEveryEngine) {
  // mg 0.5, F_max 0.8, start 5 is a stall whose foot 1 is held on its switch surface from
  // t = 2.6 (docs/model.md §1, "The push/pull switch"): under the step rule it outruns
  // max_events; under hysteresis it swings in a limit cycle. Two bands share each batch's lanes.
  const std::vector<std::string> grid = {"sweep.mg=[0.5,1.0]", "sweep.fmax=[0.8,1.0]",
                                         "sweep.initial_states=8", "sweep.switch_band=[0.001,0.01]"};
  const SweepSpec s = small_grid(grid);
  EngineOptions ref;
  ref.isa = Isa::scalar;
  ref.threads = 1;
  ref.chunk = 64;
  const auto base = run_all(s, ref);
  ASSERT_EQ(base.size(), 64u);
  for (const RunMeasures& m : base) EXPECT_EQ(m.capped_steps, 0);
  expect_same_on_every_engine(s, base);
  // the premise: the same starts under the step rule do reach the cap
  const SweepSpec step = small_grid({"sweep.mg=[0.5,1.0]", "sweep.fmax=[0.8,1.0]", "sweep.initial_states=8",
                                     "model.switch_rule=\"step\"", "model.max_events=16"});
  int capped = 0;
  for (const RunMeasures& m : run_all(step, ref)) capped += m.capped_steps > 0;
  EXPECT_GT(capped, 0);
}

TEST(Sweep, DenseSamplesAreBitIdenticalForAnyThreadsChunkAndInstructionSet) {
  // dt = 0.02 (mg = 1 refines it), sample_dt = 0.03 and t_end = 30.01: no multiples of dt
  const SweepSpec s = small_grid({"model.dt=0.02", "model.sample_dt=0.03", "model.t_end=30.01"});
  ASSERT_EQ(engine_clock(s.engine()).sample_every, 0);
  const auto base = run_all(s, EngineOptions{});
  ASSERT_EQ(base.size(), std::size_t(s.runs()));
  expect_same_on_every_engine(s, base);
  // and the dense measures are the step-end ones to the integrator's accuracy: the same grid
  // sampled every 0.02 instead
  const auto ends =
      run_all(small_grid({"model.dt=0.02", "model.sample_dt=0.02", "model.t_end=30.01"}), EngineOptions{});
  for (std::size_t i = 0; i < base.size(); ++i) {
    if (base[i].failure == analysis::Failure::none && ends[i].failure == analysis::Failure::none) {
      EXPECT_NEAR(base[i].mean_height, ends[i].mean_height, 0.02) << "run " << i;
    }
  }
}

TEST(Sweep, FloatLanesAgreeAcrossInstructionSets) {
  const SweepSpec s = small_grid();
  const auto base = run_all(s, {Isa::scalar, Precision::f32, 1, 64});
  const auto sse = run_all(s, {Isa::sse2, Precision::f32, 2, 7});
  for (std::size_t i = 0; i < base.size(); ++i) EXPECT_TRUE(same(sse[i], base[i])) << "run " << i;
  if (best_isa() == Isa::avx512) {
    const auto wide = run_all(s, {Isa::avx512, Precision::f32, 1, 64});
    for (std::size_t i = 0; i < base.size(); ++i) EXPECT_TRUE(same(wide[i], base[i])) << "run " << i;
  }
}

TEST(Sweep, PoisonedLaneFailsAloneAndNeighboursAreUnaffected) {
  const SweepSpec s = small_grid();
  const EngineOptions opt{best_isa(), Precision::f64, 1, 64};
  const auto clean = run_all(s, opt);
  const std::int64_t poisoned = 4;
  std::vector<RunMeasures> dirty;
  run_ensemble(
      s.engine(), opt, 0, s.runs(),
      [&](std::int64_t r) {
        RunInput in = s.make(r);
        if (r == poisoned) in.initial.body.vx = std::numeric_limits<double>::quiet_NaN();
        return in;
      },
      [&](std::int64_t, std::span<const RunMeasures> b) { dirty.insert(dirty.end(), b.begin(), b.end()); });
  ASSERT_EQ(dirty.size(), clean.size());
  EXPECT_EQ(dirty[poisoned].failure, analysis::Failure::nonfinite);
  EXPECT_EQ(dirty[poisoned].gait, analysis::Gait::unstable);
  EXPECT_LE(dirty[poisoned].failure_time, s.base.dt + 1e-12);  // caught on its first step
  for (std::size_t i = 0; i < clean.size(); ++i)
    if (std::int64_t(i) != poisoned) {
      EXPECT_TRUE(same(dirty[i], clean[i])) << "run " << i;
    }
}

TEST(Sweep, PaperCasesGetTheirVerdicts) {
  // The crawl and bounce presets (one run each, t = 100) and a low-F_max stall (clause c).
  auto one = [](const std::string& fmax) {
    const SweepSpec s = parse_sweep(sweep_table("", "", {"model.preset=\"crawl\"", "model.fmax=" + fmax}));
    EXPECT_EQ(s.runs(), 1);
    std::vector<RunMeasures> out;
    run_ensemble(
        s.engine(), {best_isa(), Precision::f64, 1, 8}, 0, 1, [&](std::int64_t r) { return s.make(r); },
        [&](std::int64_t, std::span<const RunMeasures> b) { out.assign(b.begin(), b.end()); });
    return out.at(0);
  };
  const RunMeasures crawl = one("1.0"), bounce = one("1.35"), stall = one("0.3");
  EXPECT_EQ(crawl.gait, analysis::Gait::crawl);
  EXPECT_GT(crawl.mean_p, 0.2);
  EXPECT_LT(crawl.mean_p, 0.5);  // docs/model.md §3: order parameter about 0.3
  EXPECT_GT(crawl.mean_speed, 0.5);
  EXPECT_EQ(bounce.gait, analysis::Gait::bounce);
  EXPECT_GT(bounce.mean_p, 0.95);
  EXPECT_GT(bounce.y_std, 1.5 * crawl.y_std);        // large vertical oscillation
  EXPECT_GT(bounce.peak_share, crawl.peak_share);    // a dominant frequency
  EXPECT_LT(bounce.mean_stroke, crawl.mean_stroke);  // shorter power stroke (paper: ~35%)
  // the whole run's displacement: x(100) - x(0) of the crawl preset's trajectory (podia simulate:
  // x(0) = 0, x(100) = 216.36143...; 216.36263 at dt = 1e-3; 215.96779 under switch_rule = "step",
  // whose feet switch eps = 1e-3 earlier in sin theta); none for a failed run
  EXPECT_NEAR(crawl.x_total, 216.3614307942116, 1e-9);
  EXPECT_GT(crawl.x_total, 4 * crawl.x_displacement);  // the metric window is a fifth of the run
  EXPECT_TRUE(std::isnan(stall.x_total));
  EXPECT_EQ(stall.failure, analysis::Failure::stall);
  EXPECT_EQ(stall.gait, analysis::Gait::unstable);
  EXPECT_LT(std::abs(stall.mean_speed), 0.05);
}

TEST(Sweep, StepsWhoseEventsOutrunMaxEventsAreCounted) {
  // A step ends with events still pending only once it has used max_events located rounds; its
  // run counts it (capped_steps; those events were applied at the step's end, first order).
  // The crawl needs at most a few rounds a step: none at the default cap, some at a cap of 1.
  // A thousand feet (the asterias rule) have tens of events a step at dt = 0.01: at the old
  // cap of 16 every step is capped, and the preset's cap of 1000 locates them all.
  auto runs = [](const std::vector<std::string>& sets, int states, double t_end) {
    std::vector<std::string> all = sets;
    all.push_back("sweep.initial_states=" + std::to_string(states));
    all.push_back("model.t_end=" + std::to_string(t_end));
    const SweepSpec s = parse_sweep(sweep_table("", "", all));
    std::vector<RunMeasures> out;
    run_ensemble(
        s.engine(), {best_isa(), Precision::f64, 1, 8}, 0, s.runs(),
        [&](std::int64_t r) { return s.make(r); },
        [&](std::int64_t, std::span<const RunMeasures> b) { out.insert(out.end(), b.begin(), b.end()); });
    return out;
  };
  for (const RunMeasures& m : runs({"model.preset=\"crawl\""}, 4, 20.0)) EXPECT_EQ(m.capped_steps, 0);
  int capped = 0;
  for (const RunMeasures& m : runs({"model.preset=\"crawl\"", "model.max_events=1"}, 4, 20.0)) {
    EXPECT_LE(m.capped_steps, 2000);  // at most once a step
    capped += m.capped_steps;
  }
  EXPECT_GT(capped, 0);
  const std::vector<std::string> many = {"model.preset=\"asterias\""};
  // steps on the grid: every one of the 20 steps
  for (const RunMeasures& m :
       runs({"model.preset=\"asterias\"", "model.max_events=16", "model.after_event=\"grid\""}, 1, 0.2))
    EXPECT_EQ(m.capped_steps, 20);
  // restarted at events: the 16 located rounds are renewed once a full dt has passed since the
  // last renewal, so a capped step (a full dt of step-end events) ends each window: 0.2 / 0.01
  // windows at most, at least one in two (a window is at most 2 dt long: dt after a cut step)
  for (const RunMeasures& m : runs({"model.preset=\"asterias\"", "model.max_events=16"}, 1, 0.2)) {
    EXPECT_LE(m.capped_steps, 20);
    EXPECT_GE(m.capped_steps, 10);
  }
  for (const RunMeasures& m : runs(many, 1, 0.2)) EXPECT_EQ(m.capped_steps, 0);
}

TEST(Sweep, TheWideMapHasTheConvergedCellFractionsAtDt001And002InDoubleAndFloat) {
  // The wide (mg, F_max) map of issue 18 on a coarse grid: light (mg = 0.25) to heavy stars,
  // weak to strong feet, 8 starts a cell, t = 100. etd4 (no refinement for the damping) at the
  // default dt = 0.01 and at dt = 0.02 (podia_accuracy's equal-accuracy step for the crawl and
  // the bounce), in double and in float, against the same runs at dt = 0.0025 in double: every
  // cell's failure and bounce fractions agree within binomial noise (the 95% Newcombe interval
  // of the difference holds 0), and almost every run keeps its gait label. (Step-end events at
  // dt = 0.01 fail this, and dt = 0.05 with the stiffness refinement off.)
  auto grid = [](const std::string& dt) {
    return parse_sweep(sweep_table("phase-mg-fmax", "",
                                   {"sweep.mg=[0.25,1.0,2.0,3.5]", "sweep.fmax=[0.4,1.0,1.6,2.4]",
                                    "sweep.initial_states=8", "model.dt=" + dt}));
  };
  const std::vector<RunMeasures> ref = run_all(grid("0.0025"), {best_isa(), Precision::f64, 1, 64});
  ASSERT_EQ(ref.size(), 128u);
  struct Case {
    std::string dt;
    Precision precision;
    int same_gait;  // at least, of 128 (measured: 126 and 124 at 0.01, 119 and 119 at 0.02)
  };
  for (const Case& k : {Case{"0.01", Precision::f64, 120}, Case{"0.01", Precision::f32, 120},
                        Case{"0.02", Precision::f64, 114}, Case{"0.02", Precision::f32, 114}}) {
    SCOPED_TRACE("dt " + k.dt + (k.precision == Precision::f32 ? " float" : " double"));
    const std::vector<RunMeasures> a = run_all(grid(k.dt), {best_isa(), k.precision, 1, 64});
    ASSERT_EQ(a.size(), 128u);
    int same_gait = 0, failing = 0, bouncing = 0, compared = 0, differ = 0;
    for (int cell = 0; cell < 16; ++cell) {
      int fa = 0, fb = 0, ba = 0, bb = 0;
      for (int j = 0; j < 8; ++j) {
        const RunMeasures &x = a[std::size_t(cell * 8 + j)], &y = ref[std::size_t(cell * 8 + j)];
        ++compared;
        differ += !same(x, y);  // another dt (or precision) integrates another trajectory
        fa += x.failure != analysis::Failure::none, fb += y.failure != analysis::Failure::none;
        ba += x.gait == analysis::Gait::bounce, bb += y.gait == analysis::Gait::bounce;
        same_gait += x.gait == y.gait;
      }
      const analysis::Estimate df = analysis::newcombe(fa, 8, fb, 8, 0.95),
                               db = analysis::newcombe(ba, 8, bb, 8, 0.95);
      EXPECT_TRUE(df.lo <= 0 && 0 <= df.hi) << "cell " << cell << ": failing " << fa << " vs " << fb;
      EXPECT_TRUE(db.lo <= 0 && 0 <= db.hi) << "cell " << cell << ": bouncing " << ba << " vs " << bb;
      failing += fb, bouncing += bb;
    }
    EXPECT_GE(same_gait, k.same_gait);
    // every run was compared, and against another integration: if the dt (or the precision)
    // never reached the runs, `a` would be the reference itself and every check above vacuous
    EXPECT_EQ(compared, 128);
    EXPECT_GT(differ, 64) << "runs at dt " << k.dt << " equal to the dt = 0.0025 reference, bit for bit";
    // the grid spans the map's regimes: some runs fail, some bounce, some crawl
    EXPECT_GT(failing, 16);
    EXPECT_GT(bouncing, 4);
    EXPECT_GT(128 - failing - bouncing, 16);
  }
}

TEST(Sweep, MeasureOrderEpsReachesEveryRun) {
  // measure.order_eps from the sweep file to the reducer of a real run: the crawl at mg = 3,
  // F_max = 0.8 (t = 100, its seed-14 start; the default switch rule) has mean p 0.7045 at
  // eps = 0.3 and 0.3245 at the default pi/50 (measured Dec 24). A sweep whose reducer kept the
  // default gap would give 0.3245 for both.
  auto mean_p = [](const std::string& eps) {
    const std::string text = "[model]\npreset = \"crawl\"\nmg = 3\nfmax = 0.8\n" +
                             (eps.empty() ? std::string() : "[measure]\norder_eps = " + eps + "\n");
    const SweepSpec s = parse_sweep(sweep_table_text("", text, "test", {}));
    EXPECT_EQ(s.runs(), 1);
    return run_all(s, EngineOptions{}).at(0).mean_p;
  };
  const double wide = mean_p("0.3"), narrow = mean_p("");
  EXPECT_NEAR(wide, 0.70448877805486143, 1e-9);
  EXPECT_NEAR(narrow, 0.32445671535447118, 1e-9);
  EXPECT_EQ(mean_p("0.06283185307179587"), narrow);  // pi/50 written out is the default
}

/// The ConfigError of the phase-mg-fmax preset with `sets`, or "no error".
std::string sweep_error(const std::vector<std::string>& sets) {
  try {
    parse_sweep(sweep_table("phase-mg-fmax", "", sets));
  } catch (const ConfigError& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(Sweep, BadSweepFilesNameTheField) {
  const auto message = sweep_error;
  EXPECT_NE(message({"sweep.bogus=[1,2]"}).find("sweep.bogus"), std::string::npos);
  EXPECT_NE(message({"sweep.mg=[]"}).find("sweep.mg"), std::string::npos);
  EXPECT_NE(message({"sweep.mg={from=1,to=2,steps=0}"}).find("sweep.mg.steps"), std::string::npos);
  EXPECT_NE(message({"sweep.feet=[2,4]"}).find("cannot be swept"), std::string::npos);
  EXPECT_NE(message({"measure.metric_to=200"}).find("measure.metric"), std::string::npos);
  EXPECT_NE(message({"sweep.mg=[-1,1]"}).find("sweep.mg"), std::string::npos);
  EXPECT_NE(message({"model.dt=-0.01"}).find("model.dt"), std::string::npos);
  EXPECT_NE(message({"rule.nope=1"}).find("rule.nope"), std::string::npos);
  EXPECT_NE(message({"extra.x=1"}).find("extra"), std::string::npos);
}

TEST(Sweep, MonteCarloLevelsPerturbTheBaseStart) {
  const SweepSpec s = parse_sweep(sweep_table("robust-ic", "", {"perturb.runs=4"}));
  ASSERT_EQ(s.axes.size(), 1u);
  EXPECT_EQ(s.axes[0].name, "theta0_std");
  EXPECT_EQ(s.runs(), 24);
  // level 0: every run is the base start; level > 0: runs differ from it and from each other
  EXPECT_EQ(s.make(0).initial.gx, s.make(3).initial.gx);
  EXPECT_NE(s.make(4).initial.gx, s.make(0).initial.gx);
  EXPECT_NE(s.make(4).initial.gx, s.make(5).initial.gx);
  // a run reproduces alone
  EXPECT_EQ(s.make(17).initial.gx, s.make(17).initial.gx);
  const SweepSpec f = parse_sweep(sweep_table("robust-fmax", "", {"perturb.runs=4"}));
  EXPECT_EQ(f.make(0).initial.fmax, f.make(1).initial.fmax);
  EXPECT_NE(f.make(20).initial.fmax, f.make(0).initial.fmax);
  EXPECT_EQ(f.make(20).initial.gx, f.make(0).initial.gx);  // the start itself is not perturbed
}

TEST(Sweep, InitialStatesFileGivesOneStateARow) {
  const auto path = std::filesystem::temp_directory_path() / "podia_sweep_states_test.csv";
  {
    std::ofstream f(path);
    f << "y0,theta_1,theta_0\n1.2,0.25,-0.5\n0.9,0.0,0.5\n";  // any column order
  }
  const SweepSpec s = parse_sweep(sweep_table("", "",
                                              {"model.preset=\"walker2\"", "sweep.fmax=[1.5,2.0]",
                                               "sweep.initial_states_file=\"" + path.string() + "\""}));
  std::filesystem::remove(path);
  EXPECT_EQ(s.states, 2);
  EXPECT_EQ(s.runs(), 4);
  // run 3 = cell 1 (F_max 2), state 1: y0 = 0.9, theta = (0.5, 0.0)
  const RunInput in = s.make(3);
  EXPECT_DOUBLE_EQ(in.initial.body.y, 0.9);
  // foot 0 along theta = 0.5 from (0, 0.9): lands at x = 0.9 tan(0.5)
  EXPECT_NEAR(in.initial.gx[0], 0.9 * std::tan(0.5), 1e-12);
  EXPECT_NEAR(in.initial.gx[1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.make(0).initial.body.y, 1.2);
}

}  // namespace
}  // namespace podia

namespace podia {
namespace {

/// The runs of `s` integrated with the default options of the tests above (scalar, 1 thread).
std::vector<RunMeasures> run_scalar(const SweepSpec& s) { return run_all(s, EngineOptions{}); }

TEST(SweepAxes, AGroupedAxisGivesTheRunsOfSeparateSweeps) {
  // dt, a wave's amplitude and a rule threshold are shared by a batch: runs with equal values
  // are integrated together, and each run equals the run of a sweep with that value fixed.
  const std::vector<std::string> base = {"model.t_end=10", "model.terrain=\"wavy\"", "sweep.mg=[1.5]",
                                         "sweep.fmax=[0.8,1.2]", "sweep.initial_states=2"};
  struct Case {
    std::string axis;
    std::vector<std::string> values;
  };
  for (const Case& c : {Case{"model.dt", {"0.005", "0.01"}}, Case{"model.wave_amplitude", {"0.1", "0.3"}},
                        Case{"\"rule.stall_speed\"", {"0.05", "0.3"}}}) {
    std::vector<std::string> sets = base;
    const std::string name = c.axis.rfind("model.", 0) == 0 ? c.axis.substr(6) : c.axis;
    sets.push_back("sweep." + name + "=[" + c.values[0] + "," + c.values[1] + "]");
    const SweepSpec s = parse_sweep(sweep_table("phase-mg-fmax", "", sets));
    ASSERT_EQ(s.groups(), 2) << c.axis;
    ASSERT_EQ(s.runs(), 8);
    const std::vector<RunMeasures> all = run_scalar(s);
    // the grouped axis is the last one: cells alternate between its two values
    for (int v = 0; v < 2; ++v) {
      std::vector<std::string> fixed = base;
      const std::string key =
          c.axis.rfind("model.", 0) == 0 ? c.axis : std::string(c.axis.substr(1, c.axis.size() - 2));
      fixed.push_back(key + "=" + c.values[std::size_t(v)]);
      const SweepSpec one = parse_sweep(sweep_table("phase-mg-fmax", "", fixed));
      const std::vector<RunMeasures> alone = run_scalar(one);
      ASSERT_EQ(alone.size(), 4u);
      for (int cell = 0; cell < 2; ++cell)
        for (int k = 0; k < 2; ++k)
          EXPECT_TRUE(same(all[std::size_t((2 * cell + v) * 2 + k)], alone[std::size_t(cell * 2 + k)]))
              << c.axis << " = " << c.values[std::size_t(v)] << ", cell " << cell << ", state " << k;
    }
  }
}

TEST(SweepAxes, GroupedRunsAreTheSameForAnyChunkAndThreads) {
  const SweepSpec s = parse_sweep(sweep_table("phase-mg-fmax", "",
                                              {"model.t_end=8", "sweep.mg=[1.0,1.5]", "sweep.fmax=[1.0]",
                                               "sweep.dt=[0.005,0.01]", "sweep.initial_states=5"}));
  const std::vector<RunMeasures> ref = run_scalar(s);
  for (int chunk : {1, 3, 7, 64}) {
    EngineOptions opt;
    opt.chunk = chunk;
    opt.threads = 2;
    opt.isa = best_isa();
    const std::vector<RunMeasures> got = run_all(s, opt);
    ASSERT_EQ(got.size(), ref.size());
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_TRUE(same(got[i], ref[i])) << "chunk " << chunk << ", run " << i;
  }
}

TEST(SweepAxes, SweptSpacingCarriesTheBodyLengthWithIt) {
  // D = N d unless given: a swept d changes the inertia as a fixed d would
  const SweepSpec s = parse_sweep(
      sweep_table("phase-mg-fmax", "", {"sweep.spacing=[0.5,1.0]", "sweep.mg=[1.5]", "sweep.fmax=[1.0]"}));
  EXPECT_DOUBLE_EQ(s.make(0).model.body_length, 5.0);
  EXPECT_DOUBLE_EQ(s.make(8).model.body_length, 10.0);
}

TEST(SweepAxes, EachValueHasOneHome) {
  const auto message = sweep_error;
  // beta_max is the rule's: a model.beta_max is refused, naming its home
  EXPECT_NE(message({"model.beta_max=0.001"}).find("rule.beta_max"), std::string::npos);
  // and the rule's value reaches the integrator's tilt backstop
  const SweepSpec s = parse_sweep(
      sweep_table("phase-mg-fmax", "",
                  {"rule.beta_max=0.001", "sweep.mg=[1.5]", "sweep.fmax=[1.0]", "sweep.initial_states=1"}));
  EXPECT_EQ(s.engine().step.beta_max, 0.001);
  const std::vector<RunMeasures> r = run_scalar(s);
  EXPECT_EQ(r[0].failure, analysis::Failure::tilt);
  // sample_dt is the model's: dt = 0.02 needs nothing else; measure.sample_dt is refused by name
  EXPECT_EQ(message({"model.dt=0.02", "model.sample_dt=0.1"}), "no error");
  EXPECT_EQ(message({"model.dt=0.02"}), "no error");  // 0.05 is 2.5 steps: dense output
  EXPECT_NE(message({"measure.sample_dt=0.1"}).find("model.sample_dt"), std::string::npos);
  EXPECT_EQ(s.engine().windows.sample_dt, 0.05);
}

TEST(SweepAxes, NonsenseIsRefusedBeforeAnyWork) {
  const auto message = sweep_error;
  EXPECT_NE(message({"model.dt=1e-300"}).find("model.t_end"), std::string::npos);  // too many steps
  EXPECT_NE(message({"sweep.initial_states=4294967297"}).find("sweep.initial_states"), std::string::npos);
  EXPECT_NE(message({"sweep.mg={from=0.5,to=3,steps=65536}", "sweep.fmax={from=0.2,to=3,steps=65536}",
                     "sweep.gamma={from=10,to=100,steps=65536}", "sweep.kp={from=0.5,to=2,steps=65536}"})
                .find("more than"),
            std::string::npos);
  EXPECT_NE(message({"model.mg=inf"}).find("model.mg"), std::string::npos);
  EXPECT_NE(message({"model.gamma=1e-320"}).find("model.gamma"),
            std::string::npos);  // mu = mg / gamma overflows
  EXPECT_NE(message({"model.l_o=nan"}).find("model.l_o"), std::string::npos);
  EXPECT_NE(message({"model.sample_dt=inf"}).find("model.sample_dt"), std::string::npos);
  EXPECT_NE(message({"rule.beta_max=-1"}).find("rule.beta_max"), std::string::npos);
  EXPECT_NE(message({"measure.order_eps=nan"}).find("measure.order_eps"), std::string::npos);
  EXPECT_NE(message({"sweep.mg=[2.0,1.0]"}).find("strictly increasing"), std::string::npos);
  EXPECT_NE(message({"sweep.mg=[1.0,1.0]"}).find("strictly increasing"), std::string::npos);
  EXPECT_NE(message({"sweep.mg={from=3,to=1,steps=3}"}).find("sweep.mg"), std::string::npos);
  // a pair of axes that is fine value by value but not together names the cell
  const std::string pair = message({"sweep.dt=[0.01,0.5]", "sweep.t_end=[0.2,100]"});  // dt > t_end
  EXPECT_NE(pair.find("[cell"), std::string::npos) << pair;
}

TEST(SweepAxes, InitialStatesFilesAreReadStrictly) {
  const auto path = std::filesystem::temp_directory_path() / "podia_sweep_states_strict.csv";
  auto message = [&](const std::string& text) {
    {
      std::ofstream f(path, std::ios::binary);
      f << text;
    }
    std::vector<double> y0;
    try {
      const auto rows = read_initial_states(path.string(), 2, y0);
      return "ok " + std::to_string(rows.size());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(message("theta_0,theta_1\n0.1,0.2\n"), "ok 1");
  EXPECT_EQ(message("\xEF\xBB\xBFtheta_0,theta_1\r\n0.1,0.2\r\n-0.3, 0.4\r\n"), "ok 2");  // BOM, CRLF, spaces
  EXPECT_NE(message("theta_0,theta_1\n0.2xyz,0.1\n").find(":2:"), std::string::npos);
  EXPECT_NE(message("theta_0,theta_1\n0.2,nan\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(message("theta_0,theta_1\n0.2,\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(message("theta_0,theta_1,theta_1\n0.2,0.1,0.1\n").find("appears twice"), std::string::npos);
  EXPECT_NE(message("theta_0,theta_1\n0.2,0.1,0.3\n").find("3 columns"), std::string::npos);
  EXPECT_NE(message("theta_0,theta_1,y0\n0.2,0.1,-1\n").find("y0"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace podia
