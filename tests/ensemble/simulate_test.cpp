// ensemble/simulate.hpp: whole runs of the paper's cases through resolve_run and simulate():
// the walker's gait and its mirror image, the crawl, the recovery duration, a touch that fails
// the run, and the stiffness policy (docs/model.md §6).
#include "ensemble/simulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "analysis/run_measures.hpp"
#include "ensemble/driver.hpp"
#include "ensemble/sampler.hpp"
#include "support.hpp"

namespace podia {
namespace {

using test::preset_config;

double column(const SimulateResult& r, std::size_t row, std::size_t col) {
  return r.samples[row * r.columns() + col];
}
constexpr std::size_t col_t = 0, col_x = 1, col_y = 2;

TEST(Simulate, WalkerWalksForwardWithAntiPhaseFeet) {
  const RunConfig c = preset_config("walker2");
  const SimulateResult r = simulate(c);
  std::printf("walker2: x(50) = %.6f, y(50) = %.6f, %zu events\n", r.final.body.x, r.final.body.y,
              r.events.size());
  EXPECT_EQ(r.final.fail, 0.0);
  EXPECT_EQ(r.final.t, 50.0);
  EXPECT_GE(r.final.body.x, 32.0);  // about 0.68 per time unit (docs/model.md §5)
  EXPECT_LE(r.final.body.x, 36.0);
  EXPECT_EQ(r.rows(), std::size_t(50 / 0.05) + 1);
  // x is nondecreasing over each stride on average: it moves forward in every 5-unit window
  for (std::size_t i = 100; i < r.rows(); i += 100)
    EXPECT_GT(column(r, i, col_x), column(r, i - 100, col_x) + 1.0);
  // The feet's detachments alternate 0, 1, 0, 1, ...: anti-phase stepping.
  std::vector<const EventRecord*> det;
  for (const EventRecord& e : r.events)
    if (e.kind == EventKind::detach) det.push_back(&e);
  ASSERT_GE(det.size(), 20u);
  for (std::size_t i = 1; i < det.size(); ++i)
    EXPECT_NE(det[i]->foot, det[i - 1]->foot) << "detach " << i << " at t = " << det[i]->t;
  // ... and each foot's detach lies near the middle of the other foot's stride (anti-phase).
  for (std::size_t i = 2; i + 2 < det.size(); ++i) {
    const double a = det[i - 1]->t, b = det[i + 1]->t;
    const double frac = (det[i]->t - a) / (b - a);
    EXPECT_GT(frac, 0.25) << det[i]->t;
    EXPECT_LT(frac, 0.75) << det[i]->t;
  }
  for (const EventRecord& e : r.events) EXPECT_NE(e.kind, EventKind::touch);
}

TEST(Simulate, DirectionMinusOneMirrorsTheWalkerExactly) {
  const SimulateResult a = simulate(preset_config("walker2", {"t_end=20"}));
  const SimulateResult b = simulate(preset_config(
      "walker2", {"t_end=20", "direction=-1", "theta0=[-0.5235987755982988, 0.5235987755982988]"}));
  ASSERT_EQ(a.rows(), b.rows());
  const int N = a.feet;
  std::size_t mismatches = 0;
  double worst = 0;
  for (std::size_t i = 0; i < a.rows(); ++i) {
    // t, x, y, beta, W | theta_n | l_n | fa_n: x and theta change sign, the rest is identical.
    for (std::size_t k = 0; k < a.columns(); ++k) {
      const bool odd = k == col_x || (k >= 5 && k < std::size_t(5 + N));
      const double want = odd ? -column(a, i, k) : column(a, i, k);
      const double got = column(b, i, k);
      worst = std::max(worst, std::abs(got - want));
      mismatches += !(got == want || (std::isnan(got) && std::isnan(want)));
    }
  }
  std::printf("mirror: %zu of %zu sample values differ, worst %.3g\n", mismatches, a.samples.size(), worst);
  EXPECT_EQ(mismatches, 0u);  // bit-exact: every operation is odd or even in x
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(b.final.body.x, -10.0);  // and it walks towards -x
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t, b.events[i].t);
    EXPECT_EQ(a.events[i].foot, b.events[i].foot);
    EXPECT_EQ(a.events[i].kind, b.events[i].kind);
  }
}

TEST(Simulate, CrawlMovesForwardWithoutTouching) {
  const SimulateResult r = simulate(preset_config("crawl"));
  std::printf("crawl: x(100) = %.4f, y(100) = %.4f, %zu events\n", r.final.body.x, r.final.body.y,
              r.events.size());
  EXPECT_EQ(r.final.fail, 0.0);
  EXPECT_EQ(r.final.t, 100.0);
  EXPECT_GT(r.final.body.x, 100.0);
  for (const EventRecord& e : r.events) EXPECT_NE(e.kind, EventKind::touch) << e.t;
  // its height stays in a band above the terrain
  double ymin = 1e9, ymax = -1e9;
  for (std::size_t i = r.rows() / 2; i < r.rows(); ++i) {
    ymin = std::min(ymin, column(r, i, col_y));
    ymax = std::max(ymax, column(r, i, col_y));
  }
  EXPECT_GT(ymin, 0.5);
  EXPECT_LT(ymax, 2.0);
}

TEST(Simulate, RecoveryDurationDelaysReattachmentByTau) {
  // tau = 0.5 through the same TOML keys as `--set tau=0.5`.
  const double tau = 0.5;
  const SimulateResult r = simulate(preset_config("walker2", {"tau=0.5", "t_end=20"}));
  std::map<int, double> detached_at;
  int strokes = 0;
  for (const EventRecord& e : r.events) {
    if (e.kind == EventKind::detach) {
      EXPECT_FALSE(detached_at.count(e.foot)) << "foot " << e.foot << " detached twice";
      detached_at[e.foot] = e.t;
    }
    if (e.kind == EventKind::attach && detached_at.count(e.foot)) {
      const double td = detached_at[e.foot];
      EXPECT_GE(e.t, td + tau - 1e-9) << "foot " << e.foot << " detached at " << td;
      EXPECT_NEAR(e.t, td + tau, 1e-9) << "the ray lands, so it reattaches when tau is over";
      detached_at.erase(e.foot);
      ++strokes;
    }
  }
  EXPECT_GE(strokes, 4);
  // During a recovery stroke the foot is reported detached: l_n = NaN and fa_n = 0 in the samples.
  const int N = r.feet;
  int checked = 0;
  for (const EventRecord& e : r.events) {
    if (e.kind != EventKind::detach) continue;
    const std::size_t row = std::size_t(std::ceil((e.t + 0.1) / 0.05));  // a sample inside (t_d, t_d + tau)
    if (row >= r.rows()) continue;
    EXPECT_TRUE(std::isnan(column(r, row, 5 + N + e.foot))) << column(r, row, col_t);
    EXPECT_EQ(column(r, row, 5 + 2 * N + e.foot), 0.0);
    ++checked;
  }
  EXPECT_GE(checked, 4);
  EXPECT_EQ(r.final.fail, 0.0);
}

TEST(Simulate, FallingBodyFailsWithATouchEvent) {
  // F_max = 0 and k_p = 0: the feet exert no force, so the body falls freely from y0 = 0.5:
  //   y(t) = 0.5 - t + 0.1 (1 - exp(-10 t))   (mu = mg / gamma = 0.1, mg = c_y = 1)
  // and touches y = 0 where that vanishes.
  const SimulateResult r = simulate(preset_config("walker2", {"y0=0.5", "fmax=0", "kp=0", "t_end=5"}));
  double t = 0.6;
  for (int i = 0; i < 50; ++i) t -= (0.5 - t + 0.1 * (1 - std::exp(-10 * t))) / (-(1 - std::exp(-10 * t)));
  std::printf("touch: fail_time = %.9f, analytic %.9f\n", r.final.fail_time, t);
  EXPECT_EQ(r.final.fail, double(fail_touch));
  EXPECT_NEAR(r.final.fail_time, t, 1e-3);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().kind, EventKind::touch);
  EXPECT_NEAR(r.events.back().t, t, 1e-3);
  // The record ends at the failure: no sample later than one sample step after it.
  EXPECT_LE(column(r, r.rows() - 1, col_t), r.final.fail_time + 0.05 + 1e-12);
  EXPECT_LT(r.rows(), std::size_t(5 / 0.05));
}

// ---- stiffness (docs/model.md §6) ----------------------------------------------------------

/// max over the samples of |x - x_ref| + |y - y_ref| (both sampled at the same times).
double state_error(const SimulateResult& a, const SimulateResult& ref) {
  EXPECT_EQ(a.rows(), ref.rows());
  double e = 0;
  for (std::size_t i = 0; i < std::min(a.rows(), ref.rows()); ++i) {
    EXPECT_EQ(column(a, i, col_t), column(ref, i, col_t));
    e = std::max(e, std::abs(column(a, i, col_x) - column(ref, i, col_x)) +
                        std::abs(column(a, i, col_y) - column(ref, i, col_y)));
  }
  return e;
}

TEST(Stiffness, CrawlNeedsNoRefinementAtDtOneHundredth) {
  // mu = 1.5 / 50 = 0.03, I = 0.04 * 0.03 * 10^2 = 0.12: bound min(0.03, 0.03, 0.012) = 0.012 >= 0.01.
  const RunConfig c = preset_config("crawl", {"t_end=1"});
  EXPECT_NEAR(stiff_time(c.model), 0.012, 1e-15);
  EXPECT_EQ(stiffness_refinement(c.model, c.dt, c.stiffness, c.stiffness_factor), 0);
  const SimulateResult r = simulate(c);
  EXPECT_EQ(r.refine, 0);
  EXPECT_EQ(r.dt_used, 0.01);
}

TEST(Stiffness, LightStarIsRefinedOrRefused) {
  // mg = 0.5, gamma = 50: mu = 0.01, I = 0.04 * 0.01 * 100 = 0.04, I / c_b = 0.004: the bound is
  // 0.004, so dt = 0.01 halves twice (0.005 > 0.004, 0.0025 <= 0.004): j = 2. That is rk4's
  // bound; etd4 (the default) is bound by sqrt(mu / (N k_p)) = 0.0316 only and does not refine.
  EXPECT_EQ(simulate(preset_config("crawl", {"mg=0.5", "t_end=1"})).refine, 0);
  const RunConfig c = preset_config("crawl", {"mg=0.5", "t_end=1", "scheme=\"rk4\""});
  EXPECT_NEAR(stiff_time(c.model), 0.004, 1e-15);
  const SimulateResult r = simulate(c);
  EXPECT_GE(r.refine, 1);
  EXPECT_EQ(r.refine, 2);
  EXPECT_EQ(r.dt_used, 0.0025);
  // Refused: a ConfigError naming dt and the bound.
  try {
    (void)preset_config("crawl", {"mg=0.5", "stiffness=\"refuse\"", "scheme=\"rk4\""});
    ADD_FAILURE() << "stiffness = refuse did not refuse dt = 0.01";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    std::printf("refused: %s\n", msg.c_str());
    EXPECT_NE(msg.find("'dt'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.004"), std::string::npos) << msg;
  }
  // dt within the bound is accepted even under refuse
  EXPECT_NO_THROW((void)preset_config("crawl", {"mg=0.5", "stiffness=\"refuse\"", "dt=0.004", "t_end=1",
                                                "sample_dt=0.04", "scheme=\"rk4\""}));
}

TEST(Stiffness, RefinedRunMatchesAFineReferenceAndTheUnrefinedDoesNot) {
  const std::initializer_list<std::string> base = {"mg=0.5", "t_end=20", "sample_dt=0.5", "scheme=\"rk4\""};
  auto run = [&](std::initializer_list<std::string> more) {
    std::vector<std::string> all(base);
    all.insert(all.end(), more);
    toml::table t = parse_toml(*presets::run_preset("crawl"), "crawl");
    for (const std::string& s : all) apply_set(t, s);
    return simulate(resolve_run(t));
  };
  const SimulateResult ref = run({"dt=0.0003125", "stiffness=\"off\""});
  const SimulateResult refined = run({});  // default policy: refine to 0.0025
  const SimulateResult off = run({"stiffness=\"off\""});
  ASSERT_EQ(ref.final.fail, 0.0);
  ASSERT_EQ(refined.refine, 2);
  ASSERT_EQ(off.refine, 0);
  const double e_ref = state_error(refined, ref), e_off = state_error(off, ref);
  std::printf(
      "light star t = 20: refined (dt 0.0025) error %.3g, unrefined (dt 0.01) error %.3g, x_ref = %.4f\n",
      e_ref, e_off, ref.final.body.x);
  EXPECT_LT(e_ref, 1e-3);
  EXPECT_LT(5 * e_ref, e_off);
  // etd4 is not refined (its bound is the feet's) and runs stably at dt = 0.01; measured, its
  // error here is that of rk4 unrefined (1.1e-2 against 9.8e-3), not that of rk4 refined: what
  // limits a light star at dt = 0.01 is then not the damping's stability (docs/model.md).
  const SimulateResult etd = run({"scheme=\"etd4\""});
  ASSERT_EQ(etd.refine, 0);
  ASSERT_EQ(etd.final.fail, 0.0);
  const double e_etd = state_error(etd, ref);
  std::printf("light star t = 20: etd4 (dt 0.01, unrefined) error %.3g\n", e_etd);
  EXPECT_LT(e_etd, 3 * e_off);
}

}  // namespace
}  // namespace podia

namespace podia {
namespace {

TEST(Simulate, ItsFootAnglesAreTheSweepSamplersBitForBit) {
  // simulate's theta columns and the ensemble's sampler (ensemble/sampler.hpp, what every
  // backend's reducer is fed) give the same bits for the same state: both take the kernels'
  // sincos and podia::atan2 (with std::atan2, about 6% of the crawl's angles differ by an ulp).
  int compared = 0;
  for (int seed = 0; seed < 6; ++seed) {
    const RunConfig c = test::preset_config("crawl", {"t_end=5", "seed=" + std::to_string(seed)});
    const SimulateResult r = simulate(c);
    const int N = c.model.feet;
    std::vector<double> row;
    sample_row(c.model, r.final, r.final.t, row);
    BatchStorage<double> b(N);
    pack(b, 0, r.final);
    const Model* mp = &c.model;
    const LaneParams<double> p = load_params<double>(&mp);
    std::vector<double> theta(static_cast<std::size_t>(N));
    const Strided<double> th{theta.data(), 1};
    const double t = r.final.t, swing = c.model.direction * c.model.dtheta;
    const bool which = true;
    const Feet<double> f = b.view();
    for (int n = 0; n < N; ++n) foot_amplitudes(p, n, f);
    double push = 0, pull = 0, pulling = -1;
    sample_lanes(p, N, FlatTerrain{}, b.lanes, f, 0.0, 1e9, &t, &which, &swing, &th,
                 [&](std::size_t, double, double, double, double, double, Strided<const double>, double,
                     double pu, double pl, double share) {
                   push = pu;
                   pull = pl;
                   pulling = share;
                 });
    // the push and pull power add up to the active power W' of the body's rates
    EXPECT_NEAR(push + pull, body_rates(p, N, f, b.lanes.body).W, 1e-12) << "seed " << seed;
    int pulls = 0;
    for (int n = 0; n < N; ++n) pulls += (r.final.att[n] > 0.5 && r.final.mode[n] < 0) ? 1 : 0;
    EXPECT_EQ(pulling, double(pulls) / N) << "seed " << seed;
    for (int n = 0; n < N; ++n) {
      EXPECT_EQ(std::memcmp(&row[std::size_t(5 + n)], &theta[std::size_t(n)], sizeof(double)), 0)
          << "seed " << seed << ", foot " << n << ": " << row[std::size_t(5 + n)] << " vs "
          << theta[std::size_t(n)];
      ++compared;
    }
  }
  EXPECT_EQ(compared, 60);
}

TEST(Simulate, AProfileSampledFromTheWavyGroundCrawlsLikeIt) {
  // wavy-fine (y = 0.2 sin(2 pi x)) tabulated every lambda / 500 on [-20, 220]: the interpolation
  // error is a (k dx)^2 / 8 = 4e-6, and the run on the table reaches the wavy run's x(100)
  // within 0.5% (measured: 2e-5). wavy-long is left out: its first differing event is a
  // reattachment 0.007 later on the table, a grazing swing ray (the wavy ray counts a pass
  // within its 1e-4 tolerance as contact, the table's ray is exact), and x(100) then ends
  // 0.65% apart, the same at a ten times finer table.
  for (const char* preset : {"wavy-fine"}) {
    const RunConfig wavy = preset_config(preset);
    const WavyTerrain w{wavy.wave_amplitude, wavy.wave_length};
    const double dx = wavy.wave_length / 500;
    const std::string path = std::string(PODIA_BINARY_DIR) + "/simulate_test_" + preset + ".csv";
    {
      std::ofstream out(path);
      out.precision(17);
      out << "x,y\n";
      for (int i = 0; - 20 + i * dx <= 220; ++i) out << -20 + i * dx << ',' << w.height(-20 + i * dx) << '\n';
    }
    const SimulateResult a = simulate(wavy);
    const SimulateResult b =
        simulate(preset_config(preset, {"terrain = \"profile\"", "profile_file = \"" + path + "\""}));
    std::printf("%s: x(100) = %.6f on the wave, %.6f on its table\n", preset, a.final.body.x, b.final.body.x);
    EXPECT_EQ(b.final.fail, 0.0);
    EXPECT_NEAR(b.final.body.x, a.final.body.x, 0.005 * a.final.body.x) << preset;
  }
}

TEST(Simulate, ALevelInclineIsTheFlatGroundAndAWallPullsTheBodyDown) {
  const SimulateResult flat = simulate(preset_config("crawl", {"t_end = 10"}));
  const SimulateResult level =
      simulate(preset_config("crawl", {"t_end = 10", "incline = 0.0", "bias = 0.0"}));
  EXPECT_EQ(std::memcmp(&flat.final.body, &level.final.body, sizeof flat.final.body), 0);
  ASSERT_EQ(flat.samples.size(), level.samples.size());  // bit for bit (NaN for detached feet too)
  EXPECT_EQ(std::memcmp(flat.samples.data(), level.samples.data(), flat.samples.size() * sizeof(double)), 0);
  // on a wall the same start climbs less far than on the level ground
  const SimulateResult wall = simulate(preset_config("crawl", {"t_end = 10", "incline = 90.0"}));
  EXPECT_LT(wall.final.body.x, flat.final.body.x);
}

TEST(Simulate, AWallWithLimitsNeverReachedIsTheWallWithoutLimits) {
  // a wall with no limits is the level model with gravity turned (the test above); limits
  // too large to reach change no bit of it
  const SimulateResult off = simulate(preset_config("crawl", {"t_end = 10", "incline = 90.0"}));
  const SimulateResult far =
      simulate(preset_config("crawl", {"t_end = 10", "incline = 90.0", "adhesion = 1e9", "friction = 1e9"}));
  EXPECT_EQ(std::memcmp(&off.final.body, &far.final.body, sizeof off.final.body), 0);
  ASSERT_EQ(off.samples.size(), far.samples.size());
  EXPECT_EQ(std::memcmp(off.samples.data(), far.samples.data(), off.samples.size() * sizeof(double)), 0);
  ASSERT_EQ(off.events.size(), far.events.size());
  for (std::size_t i = 0; i < off.events.size(); ++i) {
    EXPECT_EQ(off.events[i].t, far.events[i].t);
    EXPECT_EQ(off.events[i].kind, far.events[i].kind);
  }
}

TEST(Simulate, LetGoEventsAreCountedApartFromSteps) {
  const RunConfig c = preset_config("crawl", {"t_end = 20", "adhesion = 0.4", "friction = 1.0"});
  const SimulateResult r = simulate(c);
  int adhesion = 0, friction = 0, detach = 0;
  for (const EventRecord& e : r.events) {
    adhesion += e.kind == EventKind::adhesion;
    friction += e.kind == EventKind::friction;
    detach += e.kind == EventKind::detach;
  }
  std::printf("crawl, adhesion 0.4, friction 1.0, t = 20: %d steps, %d adhesion, %d friction\n", detach,
              adhesion, friction);
  EXPECT_GT(adhesion, 0);
  EXPECT_GT(friction, 0);  // (at 0.4 every foot lets go before l_max: no step is a detach)
  // the reducer counts them apart from the steps
  analysis::RunAccumulator acc(c.model.feet, c.model.direction, analysis::Windows{});
  for (const EventRecord& e : r.events) acc.event(e.t, e.foot, e.kind);
  EXPECT_EQ(acc.totals().adhesion_detachments, adhesion);
  EXPECT_EQ(acc.totals().friction_detachments, friction);
  EXPECT_EQ(acc.totals().steps, detach);
}

}  // namespace
}  // namespace podia
