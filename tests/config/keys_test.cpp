// config/keys.hpp: the parameter table drives reading, checking, JSON and sweep axes. Every
// test here walks the table, so a new key is tested without writing anything here.
#include "config/keys.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "config/run_config.hpp"
#include "config/sweep_config.hpp"

namespace podia {
namespace {

/// Resolves `table.key = value` (TOML text) as its own table would; returns the error ("" if none).
std::string error_of(const keys::Key& k, const std::string& value) {
  try {
    const toml::table t = parse_toml(std::string(k.name) + " = " + value, "test");
    if (k.table == "model")
      (void)resolve_run(t, "model.");
    else if (k.table == "measure")
      (void)resolve_windows(&t, 100.0, 0.05);
    else if (k.table == "rule")
      (void)resolve_rule(&t);
    else
      ADD_FAILURE() << "not a run table: " << k.dotted();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool numeric(const keys::Key& k) {
  return k.type == "number" || k.type == "whole number" || k.type == "number or list";
}
bool run_table(const keys::Key& k) { return k.table == "model" || k.table == "measure" || k.table == "rule"; }

std::string toml_number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  std::string s = os.str();
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

TEST(Keys, EveryKeyIsDeclaredOnceWithAMeaningAndAUnit) {
  std::set<std::string> seen;
  for (const keys::Key& k : keys::table()) {
    EXPECT_TRUE(seen.insert(k.dotted()).second) << k.dotted() << " twice";
    EXPECT_FALSE(k.meaning.empty()) << k.dotted();
    EXPECT_FALSE(k.unit.empty()) << k.dotted();
    EXPECT_FALSE(k.defaults.empty()) << k.dotted();
  }
  // one home each: the two keys that once had two
  EXPECT_NE(keys::find("rule", "beta_max"), nullptr);
  EXPECT_EQ(keys::find("model", "beta_max"), nullptr);
  EXPECT_NE(keys::find("model", "sample_dt"), nullptr);
  EXPECT_EQ(keys::find("measure", "sample_dt"), nullptr);
}

TEST(Keys, AValueOutsideItsRangeIsRefusedByNameWithTheRange) {
  int checked = 0;
  for (const keys::Key& k : keys::table()) {
    if (!run_table(k) || !numeric(k) || k.check.pm1) continue;
    const std::string name = "'" + k.dotted() + "'";
    std::vector<std::string> bad;  // TOML text of values just outside the range
    const bool whole = k.type == "whole number";
    auto text = [&](double v, int step) {
      return whole ? std::to_string(std::int64_t(v) + step) : toml_number(step == 0 ? v : v + step);
    };
    if (std::isfinite(k.check.lo)) bad.push_back(text(k.check.lo, k.check.lo_open ? 0 : -1));
    if (std::isfinite(k.check.hi)) bad.push_back(text(k.check.hi, k.check.hi_open ? 0 : 1));
    for (const std::string& value : bad) {
      const std::string msg = error_of(k, value);
      EXPECT_NE(msg.find(name), std::string::npos) << k.dotted() << " = " << value << ": [" << msg << "]";
      EXPECT_NE(msg.find(k.check.describe()), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      ++checked;
    }
    for (const char* v : {"nan", "inf", "-inf"}) {
      const std::string msg = error_of(k, v);
      EXPECT_NE(msg.find(name), std::string::npos) << k.dotted() << " = " << v << ": [" << msg << "]";
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Keys, SignAndWordKeysRefuseOtherValues) {
  for (const keys::Key& k : keys::table()) {
    if (!run_table(k)) continue;
    if (k.check.pm1) {
      EXPECT_NE(error_of(k, "0.5").find(k.dotted()), std::string::npos) << k.dotted();
      EXPECT_EQ(error_of(k, "-1"), "") << k.dotted();
    }
    if (k.type == "word") {
      const std::string msg = error_of(k, "\"bogus\"");
      EXPECT_NE(msg.find(k.dotted()), std::string::npos) << msg;
      EXPECT_NE(msg.find(std::string(k.check.choice_name(0))), std::string::npos)
          << msg;  // says what is allowed
      for (int i = 0; !k.check.choice_name(i).empty(); ++i) {
        const std::string word(k.check.choice_name(i));
        const std::string msg = error_of(k, "\"" + word + "\"");
        if (k.dotted() == "model.terrain" && word == "profile")  // needs its file too
          EXPECT_NE(msg.find("needs a profile_file"), std::string::npos) << msg;
        else
          EXPECT_EQ(msg, "") << k.dotted();
      }
    }
  }
}

TEST(Keys, WholeNumbersAreCheckedBeforeNarrowing) {
  // 2^32 + 1 once became 1 on its way into an int
  for (const keys::Key& k : keys::table()) {
    if (!run_table(k) || k.type != "whole number") continue;
    if (k.check.hi >= 4294967297.0) continue;
    EXPECT_NE(error_of(k, "4294967297").find(k.dotted()), std::string::npos) << k.dotted();
    EXPECT_NE(error_of(k, "1.5").find(k.dotted()), std::string::npos) << k.dotted();
  }
}

TEST(Keys, DefaultsAreWhatTheTableSaysAndJsonRecordsEveryKey) {
  const RunConfig c = resolve_run(toml::table{});
  const nlohmann::json j = to_json(c);
  const nlohmann::json w = analysis::to_json(analysis::Windows{});
  const nlohmann::json r = analysis::to_json(analysis::Rule{});
  for (const keys::Key& k : keys::table()) {
    if (!run_table(k)) continue;
    const nlohmann::json& rec = k.table == "model" ? j : k.table == "measure" ? w : r;
    const std::string name(k.name);
    if (name == "theta0") {
      EXPECT_FALSE(rec.contains(name));  // drawn from the seed unless given
      continue;
    }
    ASSERT_TRUE(rec.contains(name)) << k.dotted();
    if (k.type == "number" || k.type == "whole number") {
      // the printed default is the struct's, unless the table says it is derived
      const double v = rec[name].get<double>();
      if (k.defaults == keys::number_text(v)) continue;
      EXPECT_TRUE(k.defaults.find_first_of("Nt(") != std::string::npos)
          << k.dotted() << ": table says " << k.defaults << ", the struct has " << v;
    }
  }
}

TEST(Keys, EverySweepableKeyIsAnAxisAndEveryOtherIsRefusedByName) {
  const toml::table base = parse_toml("[model]\nt_end = 4.0\n[sweep]\ninitial_states = 1\n", "t");
  int axes = 0;
  for (const keys::Key& k : keys::table()) {
    if (!run_table(k)) continue;
    const std::string axis = k.table == "model" ? std::string(k.name) : k.dotted();
    toml::table doc = base;
    if (k.sweep == keys::Sweep::fixed) {
      doc.get_as<toml::table>("sweep")->insert_or_assign(axis, toml::array{1.0, 2.0});
      try {
        (void)parse_sweep_config(doc);
        ADD_FAILURE() << k.dotted() << " was accepted as an axis";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("sweep." + axis), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("cannot be swept"), std::string::npos) << e.what();
      }
      continue;
    }
    // two values: the default and a neighbour that the key's own table accepts
    const SweepConfig probe = parse_sweep_config(base);
    const CellConfig c0 = probe.cell(0);
    const nlohmann::json rec0 = k.table == "model"     ? to_json(c0.run)
                                : k.table == "measure" ? analysis::to_json(c0.windows)
                                                       : analysis::to_json(c0.rule);
    const double d = rec0[std::string(k.name)].is_array() ? rec0[std::string(k.name)][0].get<double>()
                                                          : rec0[std::string(k.name)].get<double>();
    double other = NAN;
    for (double v : {d + 1.0, d + 0.5, d + 0.25, d * 1.5, -d, d - 0.5, d * 0.5}) {
      if (!(v > d) && !(v < d)) continue;
      toml::table trial = doc;
      trial.get_as<toml::table>("sweep")->insert_or_assign(axis, toml::array{std::min(d, v), std::max(d, v)});
      try {
        (void)parse_sweep_config(trial);
        other = v;
        break;
      } catch (const ConfigError&) {
      }
    }
    ASSERT_TRUE(std::isfinite(other)) << "no second value found for " << k.dotted();
    doc.get_as<toml::table>("sweep")->insert_or_assign(axis,
                                                       toml::array{std::min(d, other), std::max(d, other)});
    const SweepConfig s = parse_sweep_config(doc);
    ASSERT_EQ(s.cells(), 2) << k.dotted();
    EXPECT_EQ(s.groups(), k.sweep == keys::Sweep::group ? 2 : 1) << k.dotted();
    const CellConfig c1 = s.cell(1);
    const nlohmann::json rec = k.table == "model"     ? to_json(c1.run)
                               : k.table == "measure" ? analysis::to_json(c1.windows)
                                                      : analysis::to_json(c1.rule);
    const nlohmann::json& got = rec[std::string(k.name)];
    EXPECT_EQ(got.is_array() ? got[0].get<double>() : got.get<double>(), std::max(d, other)) << k.dotted();
    ++axes;
  }
  EXPECT_GT(axes, 30);
}

TEST(Keys, DidYouMeanNamesTheNearestNameOnlyWhenItIsNear) {
  const std::vector<std::string_view> known = {"simulate", "sweep", "stand", "mg", "gamma"};
  EXPECT_EQ(keys::did_you_mean("simulat", known), " (did you mean 'simulate'?)");  // one deletion
  EXPECT_EQ(keys::did_you_mean("swepe", known), " (did you mean 'sweep'?)");       // two edits
  EXPECT_EQ(keys::did_you_mean("mgg", known), " (did you mean 'mg'?)");
  EXPECT_EQ(keys::did_you_mean("sweeeeep", known), "");  // three edits
  EXPECT_EQ(keys::did_you_mean("mu", known), "");        // one edit of two letters is half the word
  EXPECT_EQ(keys::did_you_mean("", known), "");
  EXPECT_EQ(keys::did_you_mean("gamma", {}), "");
}

TEST(Keys, KeyTableDocIsTheGeneratedOne) {
  std::ifstream in(std::string(PODIA_SOURCE_DIR) + "/docs/keys.md");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string begin = "<!-- keys:begin (podia keys --markdown) -->\n", end = "<!-- keys:end -->";
  const auto a = text.find(begin), b = text.find(end);
  ASSERT_NE(a, std::string::npos) << "docs/keys.md has no generated key table";
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(text.substr(a + begin.size(), b - a - begin.size()), keys::format_markdown())
      << "regenerate it: podia keys --markdown";
}

}  // namespace
}  // namespace podia
