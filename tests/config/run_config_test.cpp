// config/run_config.hpp: TOML keys -> RunConfig, with one-line errors that name the key;
// `--set` assignments; the layering preset < file < set; every preset resolves.
#include "config/run_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>
#include <variant>

#include "config/sweep_config.hpp"
#include "io/io.hpp"
#include "presets/presets.hpp"

namespace podia {
namespace {

/// The message of the ConfigError that resolving `text` raises ("" if none).
std::string error_of(const std::string& text) {
  try {
    (void)resolve_run(parse_toml(text, "test"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_ERROR_NAMES(text, key)                                           \
  do {                                                                          \
    const std::string msg_ = error_of(text);                                    \
    EXPECT_NE(msg_.find("'" key "'"), std::string::npos) << "[" << msg_ << "]"; \
    EXPECT_EQ(msg_.find('\n'), std::string::npos) << msg_;                      \
  } while (0)

TEST(RunConfig, WindowsDefaultToTheLastFifthAndTheSecondHalfOfTEnd) {
  // docs/model.md §2: for another t_end the windows scale to the last fifth (metric) and the
  // second half (spectrum, strokes); t_end = 40 and 10 keep every edge a whole number.
  for (const double t_end : {40.0, 10.0}) {
    const analysis::Windows w = resolve_windows(nullptr, t_end, 0.05);
    EXPECT_EQ(w.metric_from, 0.8 * t_end);
    EXPECT_EQ(w.metric_to, t_end);
    EXPECT_EQ(w.spectrum_from, t_end / 2);
    EXPECT_EQ(w.spectrum_to, t_end);
    EXPECT_EQ(w.stroke_from, t_end / 2);
    EXPECT_EQ(w.stroke_to, t_end);
    EXPECT_EQ(w.sample_dt, 0.05);
  }
  // a [measure] table's window wins over the scaled default
  const toml::table t = parse_toml("metric_from = 3\nspectrum_from = 1\n", "test");
  const analysis::Windows w = resolve_windows(&t, 10.0, 0.05);
  EXPECT_EQ(w.metric_from, 3.0);
  EXPECT_EQ(w.spectrum_from, 1.0);
  EXPECT_EQ(w.stroke_from, 5.0);
}

TEST(RunConfig, OrderGapScalesWithOneOverNAboveTenFeet) {
  // docs/model.md §4, "Many feet": pi/50 up to ten feet, pi/50 x 10/N above, a given key wins
  const double pi50 = std::numbers::pi / 50;
  for (const int n : {2, 10}) EXPECT_EQ(resolve_windows(nullptr, 100, 0.05, n).order_eps, pi50) << n;
  EXPECT_EQ(resolve_windows(nullptr, 100, 0.05, 1000).order_eps, pi50 * (10.0 / 1000));
  EXPECT_EQ(resolve_windows(nullptr, 100, 0.05, 20).order_eps, pi50 / 2);
  const toml::table t = parse_toml("order_eps = 0.1\n", "test");
  EXPECT_EQ(resolve_windows(&t, 100, 0.05, 1000).order_eps, 0.1);
  // a run's config carries it through: the asterias preset's thousand feet
  toml::table m;
  m.insert("feet", 1000);
  m.insert("spacing", 0.01);
  const SimulateConfig sc = resolve_simulate(m);
  EXPECT_EQ(sc.windows.order_eps, pi50 * 0.01);
}

TEST(RunConfig, DefaultsAreTheCrawlModel) {
  const RunConfig c = resolve_run(toml::table{});
  EXPECT_EQ(c.model.feet, 10);
  EXPECT_EQ(c.model.mg, 1.5);
  EXPECT_EQ(c.model.gamma, 50.0);
  EXPECT_EQ(c.model.body_length, 10.0);  // D = N d
  EXPECT_EQ(c.fmax, std::vector<double>(10, 1.0));
  EXPECT_FALSE(c.theta0.has_value());
  EXPECT_EQ(c.dt, 0.01);
  EXPECT_EQ(c.events, EventsMode::located);
  EXPECT_EQ(c.stiffness, StiffnessPolicy::refine);
  EXPECT_EQ(c.scheme, Scheme::etd4);
  EXPECT_EQ(c.kinks, KinksMode::located);
  const StepConfig s = step_config(c, analysis::Rule{});
  EXPECT_EQ(s.scheme, Scheme::etd4);
  EXPECT_TRUE(s.kinks);
  const RunConfig old = resolve_run(parse_toml("scheme = \"rk4\"\nkinks = \"ignored\"\n", "test"));
  EXPECT_EQ(step_config(old, analysis::Rule{}).scheme, Scheme::rk4);
  EXPECT_FALSE(step_config(old, analysis::Rule{}).kinks);
}

TEST(RunConfig, TheSwitchRuleIsHysteresisWithItsBandAndStepHasNone) {
  const RunConfig c = resolve_run(toml::table{});
  EXPECT_EQ(c.switch_rule, SwitchRule::hysteresis);
  EXPECT_EQ(c.model.switch_band, 1e-3);
  EXPECT_EQ(c.max_events, 100);
  const RunConfig step = resolve_run(parse_toml("switch_rule = \"step\"\n", "test"));
  EXPECT_EQ(step.model.switch_band, 0.0);  // the sign itself
  EXPECT_EQ(resolve_run(parse_toml("switch_band = 0.01\n", "test")).model.switch_band, 0.01);
  // a band is the hysteresis rule's; the step rule has none to give
  EXPECT_ERROR_NAMES("switch_rule = \"step\"\nswitch_band = 0.01\n", "switch_band");
  EXPECT_EQ(error_of("switch_rule = \"step\"\nswitch_band = 0.0\n"), "");
  EXPECT_ERROR_NAMES("switch_band = -0.01\n", "switch_band");
  EXPECT_ERROR_NAMES("switch_rule = \"filippov\"\n", "switch_rule");
}

TEST(RunConfig, UnknownKeyIsNamed) {
  EXPECT_ERROR_NAMES("feet = 2\nfmaxx = 1.0\n", "fmaxx");
  EXPECT_ERROR_NAMES("colour = \"red\"\n", "colour");
  // `where` prefixes the name
  try {
    (void)resolve_run(parse_toml("bogus = 1", "t"), "model.");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'model.bogus'"), std::string::npos) << e.what();
  }
}

TEST(RunConfig, ListLengthsMustMatchTheFeet) {
  EXPECT_ERROR_NAMES("feet = 2\ntheta0 = [0.1]\n", "theta0");
  EXPECT_ERROR_NAMES("feet = 2\ntheta0 = [0.1, 0.2, 0.3]\n", "theta0");
  EXPECT_ERROR_NAMES("feet = 2\nfmax = [1.0, 1.0, 1.0]\n", "fmax");
  EXPECT_ERROR_NAMES("feet = 3\nfmax = [1.0, 1.0]\n", "fmax");
  EXPECT_ERROR_NAMES("feet = 2\nfmax = [1.0, -1.0]\n", "fmax");
  EXPECT_ERROR_NAMES("feet = 2\ntheta0 = [0.1, 2.0]\n", "theta0");  // |theta| >= pi/2
  // one value broadcasts; N values are per foot
  EXPECT_EQ(resolve_run(parse_toml("feet = 3\nfmax = 1.2", "t")).fmax, std::vector<double>(3, 1.2));
  EXPECT_EQ(resolve_run(parse_toml("feet = 2\nfmax = [1.0, 2]", "t")).fmax, (std::vector<double>{1.0, 2.0}));
  const RunConfig c = resolve_run(parse_toml("feet = 2\ntheta0 = [0.5, -0.5]", "t"));
  ASSERT_TRUE(c.theta0.has_value());
  EXPECT_EQ(*c.theta0, (std::vector<double>{0.5, -0.5}));
}

TEST(RunConfig, BadValuesAreNamed) {
  EXPECT_ERROR_NAMES("dt = 0.0\n", "dt");
  EXPECT_ERROR_NAMES("dt = -0.01\n", "dt");
  EXPECT_ERROR_NAMES("feet = 0\n", "feet");
  EXPECT_ERROR_NAMES("feet = -3\n", "feet");
  EXPECT_ERROR_NAMES("feet = 2.5\n", "feet");
  EXPECT_ERROR_NAMES("l_min = 2.0\nl_max = 2.0\n", "l_min");
  EXPECT_ERROR_NAMES("l_min = 2.5\nl_max = 2.0\n", "l_min");
  EXPECT_ERROR_NAMES("l_c = 2.0\n", "l_c");
  EXPECT_ERROR_NAMES("mg = 0\n", "mg");
  EXPECT_ERROR_NAMES("tau = -1\n", "tau");
  EXPECT_ERROR_NAMES("direction = 0.5\n", "direction");
  EXPECT_ERROR_NAMES("terrain = \"ice\"\n", "terrain");
  EXPECT_ERROR_NAMES("mg = \"heavy\"\n", "mg");
  EXPECT_ERROR_NAMES("events = \"sometimes\"\n", "events");
  EXPECT_ERROR_NAMES("stiffness = \"maybe\"\n", "stiffness");
  EXPECT_ERROR_NAMES("t_end = 1e300\n", "t_end");           // absurdly many steps
  EXPECT_ERROR_NAMES("sample_dt = 1e-300\n", "sample_dt");  // absurdly many samples
  EXPECT_ERROR_NAMES("scheme = \"rk45\"\n", "scheme");
  EXPECT_ERROR_NAMES("kinks = \"smoothed\"\n", "kinks");
  EXPECT_ERROR_NAMES("y0 = 0\n", "y0");
  EXPECT_ERROR_NAMES("bias = 1.0\n", "bias");
  EXPECT_ERROR_NAMES("bias = -1.0\n", "bias");
  EXPECT_ERROR_NAMES("incline = 180.0\n", "incline");
  EXPECT_ERROR_NAMES("incline = -180.0\n", "incline");
}

TEST(RunConfig, StiffnessRefuseNamesDtAndTheBound) {
  // mg = 0.5, gamma = 50, N = 10, d = 1: mu = 0.01, I / c_b = 0.04 * 0.01 * 100 / 10 = 0.004
  // (rk4's bound); etd4 is bound by sqrt(mu / (N k_p)) = sqrt(0.001) = 0.0316 only.
  const std::string msg = error_of("mg = 0.5\nstiffness = \"refuse\"\nscheme = \"rk4\"\n");
  EXPECT_NE(msg.find("'dt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.004"), std::string::npos) << msg;
  Model m;
  m.mg = 0.5;
  EXPECT_NEAR(stiff_time(m), 0.004, 1e-15);
  EXPECT_EQ(stiffness_refinement(m, 0.01, StiffnessPolicy::refine, 1.0), 2);  // 0.01 -> 0.0025
  EXPECT_EQ(stiffness_refinement(m, 0.004, StiffnessPolicy::refine, 1.0), 0);
  EXPECT_EQ(stiffness_refinement(m, 0.01, StiffnessPolicy::off, 1.0), 0);
  EXPECT_EQ(stiffness_refinement(m, 0.01, StiffnessPolicy::refine, 0.5), 3);  // bound 0.002 -> 0.00125
  EXPECT_THROW(stiffness_refinement(m, 0.01, StiffnessPolicy::refuse, 1.0), ConfigError);
  // etd4 (the default): the same light star runs at dt = 0.01 unrefined; dt = 0.04 breaks 0.0316
  RunConfig c = resolve_run(parse_toml("mg = 0.5\nstiffness = \"refuse\"\n", "test"));
  EXPECT_NEAR(spring_time(c.model), std::sqrt(0.001), 1e-15);
  EXPECT_EQ(stiff_time(c), spring_time(c.model));
  EXPECT_EQ(stiffness_refinement(c), 0);
  const std::string msg2 = error_of("mg = 0.5\nstiffness = \"refuse\"\ndt = 0.04\nsample_dt = 0.08\n");
  EXPECT_NE(msg2.find("etd4"), std::string::npos) << msg2;
  c.dt = 0.04;
  c.stiffness = StiffnessPolicy::refine;
  EXPECT_EQ(stiffness_refinement(c), 1);  // 0.04 -> 0.02
  c.scheme = Scheme::rk4;
  EXPECT_EQ(stiffness_refinement(c), 4);  // 0.04 -> 0.0025
  c.model.kp = 0;
  c.scheme = Scheme::etd4;
  EXPECT_EQ(stiffness_refinement(c), 0);  // no springs: nothing bounds etd4
}

TEST(RunConfig, TerrainsAndTheStairsTilt) {
  const RunConfig w =
      resolve_run(parse_toml("terrain = \"wavy\"\nwave_amplitude = 0.3\nwave_length = 5", "t"));
  ASSERT_TRUE(std::holds_alternative<WavyTerrain>(make_terrain(w)));
  EXPECT_EQ(std::get<WavyTerrain>(make_terrain(w)).amplitude, 0.3);
  EXPECT_EQ(std::get<WavyTerrain>(make_terrain(w)).wavelength, 5.0);
  const RunConfig s =
      resolve_run(parse_toml("terrain = \"stairs\"\nstair_width = 1\nstair_height = 0.25", "t"));
  ASSERT_TRUE(std::holds_alternative<StairsTerrain>(make_terrain(s)));
  EXPECT_NEAR(s.beta0, std::atan(0.25), 1e-15);  // starts tilted to the slope (docs/model.md §2)
}

TEST(ApplySet, DottedKeysAndTomlValues) {
  toml::table t;
  apply_set(t, "theta0=[0.5,-0.5]");
  apply_set(t, "t_end = 5");
  apply_set(t, "terrain=wavy");  // a bare word is a string
  apply_set(t, "events=\"step-end\"");
  apply_set(t, "model.inner.mg=2.5");
  const toml::array* th = t["theta0"].as_array();
  ASSERT_NE(th, nullptr);
  ASSERT_EQ(th->size(), 2u);
  EXPECT_EQ(th->get(0)->value<double>(), 0.5);
  EXPECT_EQ(th->get(1)->value<double>(), -0.5);
  EXPECT_EQ(t["t_end"].value<std::int64_t>(), 5);
  EXPECT_EQ(t["terrain"].value<std::string>(), "wavy");
  EXPECT_EQ(t["events"].value<std::string>(), "step-end");
  EXPECT_EQ(t["model"]["inner"]["mg"].value<double>(), 2.5);
  // a later --set overrides an earlier one
  apply_set(t, "t_end=7.5");
  EXPECT_EQ(t["t_end"].value<double>(), 7.5);
  // errors
  EXPECT_THROW(apply_set(t, "no_equals_sign"), ConfigError);
  EXPECT_THROW(apply_set(t, "=3"), ConfigError);
  EXPECT_THROW(apply_set(t, "theta0=[0.5,"), ConfigError);
  EXPECT_THROW(apply_set(t, "t_end.sub=1"), ConfigError);  // t_end is not a table
  try {
    apply_set(t, "fmax=[1,");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'fmax'"), std::string::npos) << e.what();
  }
  // --set values resolve like file values
  toml::table u;
  apply_set(u, "feet=2");
  apply_set(u, "theta0=[0.5,-0.5]");
  apply_set(u, "terrain=flat");
  const RunConfig c = resolve_run(u);
  EXPECT_EQ(c.model.feet, 2);
  EXPECT_EQ(*c.theta0, (std::vector<double>{0.5, -0.5}));
}

TEST(Layering, PresetThenFileThenSet) {
  // The CLI's order: preset, merged with the file, then each --set.
  toml::table t = parse_toml(*presets::run_preset("walker2"), "preset walker2");
  merge_into(t, parse_toml("t_end = 20.0\nmg = 2.0\ngamma = 20.0\n", "file.toml"));
  apply_set(t, "t_end=5");
  const RunConfig c = resolve_run(t);
  EXPECT_EQ(c.t_end, 5.0);     // set beats file beats preset (50)
  EXPECT_EQ(c.model.mg, 2.0);  // file beats preset (1)
  EXPECT_EQ(c.model.gamma, 20.0);
  EXPECT_EQ(c.fmax, (std::vector<double>{2.0, 2.0}));  // preset beats the default (1)
  EXPECT_EQ(c.model.feet, 2);
  EXPECT_EQ(c.model.spacing, 0.0);
  // merge_into merges nested tables key by key
  toml::table a = parse_toml("[x]\np = 1\nq = 2\n", "a"), b = parse_toml("[x]\nq = 3\n", "b");
  merge_into(a, b);
  EXPECT_EQ(a["x"]["p"].value<std::int64_t>(), 1);
  EXPECT_EQ(a["x"]["q"].value<std::int64_t>(), 3);
}

TEST(Layering, ModelKeysMayBeWrittenAsPodiaKeysNamesThem) {
  // `podia keys` names a run's keys model.KEY; `podia simulate --set model.mg=2` and a file's
  // [model] table mean what the bare keys mean, and the later source still wins.
  EXPECT_EQ(resolve_run(run_table("crawl", "", {"model.mg=2.5"})).model.mg, 2.5);
  EXPECT_EQ(resolve_run(run_table("crawl", "", {"model.mg=2.5", "mg=0.75"})).model.mg, 0.75);
  EXPECT_EQ(resolve_run(run_table("crawl", "", {"mg=0.75", "model.mg=2.5"})).model.mg, 2.5);
  const std::string path = testing::TempDir() + "podia_model_table.toml";
  { std::ofstream(path) << "[model]\nmg = 2.0\ngamma = 20.0\n"; }
  const RunConfig c = resolve_run(run_table("walker2", path, {"model.t_end=5"}));
  EXPECT_EQ(c.model.mg, 2.0);
  EXPECT_EQ(c.model.gamma, 20.0);
  EXPECT_EQ(c.t_end, 5.0);
  EXPECT_EQ(c.model.feet, 2);  // the preset's, untouched
  std::remove(path.c_str());
  // an unknown key under model. is named as such; model itself must be a table
  try {
    (void)resolve_run(run_table("crawl", "", {"model.mgg=1"}));
    ADD_FAILURE() << "model.mgg was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mgg"), std::string::npos) << e.what();
  }
  try {
    (void)run_table("crawl", "", {"model=3"});
    ADD_FAILURE() << "model = 3 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'model'"), std::string::npos) << e.what();
  }
}

TEST(Parse, SyntaxErrorNamesOriginAndLine) {
  try {
    (void)parse_toml("feet = 2\nmg = = 3\n", "my.toml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("my.toml:2"), std::string::npos) << m;
  }
  EXPECT_THROW(parse_toml_file("/nonexistent/podia.toml"), podia::io::IoError);
}

TEST(Presets, EveryPresetResolvesToItsCase) {
  const auto names = presets::run_preset_names();
  EXPECT_EQ(names.size(), 8u);
  for (auto n : names) {
    const auto text = presets::run_preset(n);
    ASSERT_TRUE(text.has_value()) << n;
    EXPECT_NO_THROW((void)resolve_run(parse_toml(*text, n))) << n;
  }
  EXPECT_FALSE(presets::run_preset("nope").has_value());
  const RunConfig w = resolve_run(parse_toml(*presets::run_preset("walker2"), "w"));
  EXPECT_EQ(w.model.feet, 2);
  EXPECT_EQ(w.model.mg, 1.0);
  EXPECT_EQ(w.model.gamma, 10.0);
  ASSERT_TRUE(w.theta0.has_value());
  EXPECT_NEAR((*w.theta0)[0], std::numbers::pi / 6, 1e-15);
  EXPECT_NEAR((*w.theta0)[1], -std::numbers::pi / 6, 1e-15);
  const RunConfig b = resolve_run(parse_toml(*presets::run_preset("bounce"), "b"));
  EXPECT_EQ(b.fmax, std::vector<double>(10, 1.35));
  EXPECT_EQ(b.seed, 14u);
  // Table 1's rule: F_max = mg / (0.1 N) = 1.5 / 100 on each of the 1000 feet
  const RunConfig a = resolve_run(parse_toml(*presets::run_preset("asterias"), "a"));
  EXPECT_EQ(a.model.feet, 1000);
  EXPECT_EQ(a.fmax, std::vector<double>(1000, 1.5 / (0.1 * 1000)));
  EXPECT_EQ(a.model.body_length, 10.0);
}

TEST(Json, RecordsTheResolvedParameters) {
  const RunConfig c =
      resolve_run(parse_toml("feet = 2\ntheta0 = [0.1, -0.1]\nterrain = \"wavy\"\ntau = 0.5", "t"));
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["feet"], 2);
  EXPECT_EQ(j["tau"], 0.5);
  EXPECT_EQ(j["terrain"], "wavy");
  EXPECT_EQ(j["wave_amplitude"], 0.2);
  EXPECT_EQ(j["theta0"].size(), 2u);
  EXPECT_EQ(j["stiffness"], "refine");
  EXPECT_EQ(j["events"], "located");
  EXPECT_EQ(j["scheme"], "etd4");
  EXPECT_EQ(j["kinks"], "located");
  // every key of the [model] table appears (theta0 only when given)
  const nlohmann::json d = to_json(resolve_run(toml::table{}));
  for (const keys::Key* k : keys::of("model")) {
    if (k->name == "theta0") continue;
    EXPECT_TRUE(d.contains(std::string(k->name))) << k->name;
  }
}

/// Writes `text` to a file of the test's own in the build folder; returns its path.
std::string profile_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(PODIA_BINARY_DIR) + "/run_config_test_" + name + ".csv";
  std::ofstream(path) << text;
  return path;
}

std::string profile_error(const std::string& name, const std::string& text) {
  return error_of("terrain = \"profile\"\nprofile_file = \"" + profile_file(name, text) + "\"\n");
}

TEST(RunConfig, AProfileFileIsReadAndItsTerrainIsPiecewiseLinear) {
  const std::string path = profile_file("good", "x,y\n# a tent\n-1, 0\n0,0.5\n\n1,0\r\n");
  const RunConfig c =
      resolve_run(parse_toml("terrain = \"profile\"\nprofile_file = \"" + path + "\"\n", "t"));
  const Terrain t = make_terrain(c);
  ASSERT_TRUE(std::holds_alternative<ProfileTerrain>(t));
  const auto& p = std::get<ProfileTerrain>(t);
  EXPECT_EQ(p.size(), 3);
  EXPECT_EQ(p.height(-0.5), 0.25);
  EXPECT_EQ(p.height(0.5), 0.25);
  EXPECT_EQ(to_json(c)["profile_file"], path);
}

TEST(RunConfig, BadProfileFilesGetOneLineErrorsNamingFileAndLine) {
  auto expect = [](const std::string& msg, const std::string& what) {
    EXPECT_NE(msg.find("'profile_file'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  };
  expect(profile_error("cols", "0,0\n1,2,3\n"), "line 2: needs 2 columns x,y (got 3)");
  expect(profile_error("one", "0\n"), "line 1: needs 2 columns");
  expect(profile_error("word", "0,0\n1,high\n"), "line 2: 'high' is not a number");
  expect(profile_error("nan", "0,0\n1,nan\n"), "line 2: 'nan' is not finite");
  expect(profile_error("order", "0,0\n1,0\n1,1\n"), "line 3: x must increase strictly");
  expect(profile_error("back", "0,0\n2,0\n1,1\n"), "line 3: x must increase strictly");
  expect(profile_error("short", "x,y\n0,0\n"), "needs at least 2 rows");
  // a file that cannot be read is an OS error (exit 1), naming the file and the error
  try {
    (void)resolve_run(parse_toml("terrain = \"profile\"\nprofile_file = \"/nonexistent/ground.csv\"\n", "t"));
    ADD_FAILURE() << "no error";
  } catch (const podia::io::IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/ground.csv: cannot read profile_file: No such file or directory");
  }
  expect(error_of("terrain = \"profile\"\n"), "needs a profile_file");
  EXPECT_NE(profile_error("cols2", "0,0\n1,2,3\n").find("run_config_test_cols2.csv line 2"),
            std::string::npos);
}

TEST(RunConfig, AProfileIsReadByEachResolveAndHeldByItsConfigNeverCachedByPath) {
  const std::string path = profile_file("reread", "0,0\n1,0.5\n");
  const std::string doc = "terrain = \"profile\"\nprofile_file = \"" + path + "\"\n";
  const RunConfig a = resolve_run(parse_toml(doc, "t"));
  profile_file("reread", "0,0\n1,0.25\n");  // the same path, another ground
  const RunConfig b = resolve_run(parse_toml(doc, "t"));
  const Terrain ta = make_terrain(a), tb = make_terrain(b);
  EXPECT_EQ(std::get<ProfileTerrain>(ta).height(1.0), 0.5) << "a config keeps the rows it was resolved with";
  EXPECT_EQ(std::get<ProfileTerrain>(tb).height(1.0), 0.25) << "a new resolve reads the file again";
  EXPECT_NE(a.profile.fnv1a64, b.profile.fnv1a64);
  EXPECT_EQ(a.profile.fnv1a64, podia::io::fnv1a64_hex("0,0\n1,0.5\n"));
  // a config resolved beside it (a sweep's cell) shares the rows it is given, unread
  const RunConfig c = resolve_run(parse_toml(doc + "mg = 2\n", "t"), "", &a);
  EXPECT_EQ(c.profile.x, a.profile.x);
}

TEST(RunConfig, RoughGroundIsSeededWithTheRmsItWasAsked) {
  const RunConfig c =
      resolve_run(parse_toml("terrain = \"rough\"\nrough_rms = 0.05\nrough_length = 2.0\n", "t"));
  const Terrain ta = make_terrain(c), tb = make_terrain(c);  // held: get<> of a temporary dangles
  const auto& a = std::get<ProfileTerrain>(ta);
  const auto& b = std::get<ProfileTerrain>(tb);
  EXPECT_EQ(*a.ys, *b.ys);  // the same seed, the same ground
  double sum = 0, sq = 0;
  for (double y : *a.ys) sum += y, sq += y * y;
  const double n = double(a.ys->size());
  const double rms = std::sqrt(sq / n - (sum / n) * (sum / n));
  EXPECT_NEAR(rms, 0.05, 0.015);  // 64 random modes over 300 lengths: within 30%
  EXPECT_EQ(a.xs->front(), -300.0);
  EXPECT_NEAR(a.xs->at(1) - a.xs->at(0), 2.0 / 16, 1e-12);
  const RunConfig d = resolve_run(
      parse_toml("terrain = \"rough\"\nrough_rms = 0.05\nrough_length = 2.0\nrough_seed = 1\n", "t"));
  EXPECT_NE(*std::get<ProfileTerrain>(make_terrain(d)).ys, *a.ys);
  EXPECT_ERROR_NAMES("terrain = \"rough\"\nrough_length = 0.0\n", "rough_length");
  EXPECT_ERROR_NAMES("terrain = \"rough\"\nrough_rms = -0.1\n", "rough_rms");
  EXPECT_ERROR_NAMES("terrain = \"rough\"\nrough_length = 1e-6\n", "rough_extent");
}

}  // namespace
}  // namespace podia
