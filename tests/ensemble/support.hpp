#pragma once
// Test support for the ensemble tests: runs from presets and `--set`-style overrides.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <string_view>

#include "config/run_config.hpp"
#include "presets/presets.hpp"

namespace podia::test {

/// resolve_run(preset < sets), the same layering `podia simulate --preset P --set ...` uses.
inline RunConfig preset_config(std::string_view name, std::initializer_list<std::string> sets = {}) {
  const auto text = presets::run_preset(name);
  EXPECT_TRUE(text.has_value()) << name;
  toml::table t = parse_toml(*text, name);
  for (const std::string& s : sets) apply_set(t, s);
  return resolve_run(t);
}

}  // namespace podia::test
