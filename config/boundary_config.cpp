#include "config/boundary_config.hpp"

#include "config/run_config.hpp"
#include "config/sweep_config.hpp"
#include "presets/presets.hpp"

namespace podia {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw ConfigError("key 'boundary." + key + "': " + what);
}

void read(const toml::node& n, const keys::Key& k, double& out) {
  if (!(n.is_integer() || n.is_floating_point())) fail(std::string(k.name), "must be a number");
  out = *n.value<double>();
  keys::require_value(k.dotted(), k.check, out);
}

void read(const toml::node& n, const keys::Key& k, int& out) {
  if (!n.is_integer()) fail(std::string(k.name), "must be a whole number");
  const double v = double(*n.value<std::int64_t>());
  keys::require_value(k.dotted(), k.check, v);
  out = int(v);
}

template <class E>
requires std::is_enum_v<E>
void read(const toml::node& n, const keys::Key& k, E& out) {
  const int i = n.is_string() ? k.check.choice_index(*n.value<std::string>()) : -1;
  if (i < 0) fail(std::string(k.name), "must be one of " + k.check.describe());
  out = E(i);
}

}  // namespace

std::string to_string(BoundaryMeasure m) {
  return std::string(keys::find("boundary", "measure")->check.choice_name(int(m)));
}

BoundarySettings resolve_boundary(const toml::table* table) {
  BoundarySettings s;
  if (!table) return s;
  for (auto&& [k, v] : *table)
    if (!keys::find("boundary", k.str()))
      fail(std::string(k.str()), "unknown key" + keys::did_you_mean(k.str(), keys::names_of("boundary")) +
                                     " (`podia keys` lists the [boundary] keys)");
#define PODIA_READ_BOUNDARY(key, ...) \
  if (const toml::node* n = table->get(#key)) read(*n, *keys::find("boundary", #key), s.key);
  PODIA_BOUNDARY_KEYS(PODIA_READ_BOUNDARY)
#undef PODIA_READ_BOUNDARY
  if (s.measure == BoundaryMeasure::limits && !(s.level >= 0 && s.level <= 1))
    fail("level", "must be >= 0 and <= 1 for measure = \"limits\", a fraction (got " +
                      keys::number_text(s.level) + ")");
  return s;
}

nlohmann::json to_json(const BoundarySettings& s) {
  return {{"measure", to_string(s.measure)},
          {"level", s.level},
          {"resolution", s.resolution},
          {"max_starts", s.max_starts}};
}

toml::table boundary_table(const std::string& preset, const std::string& file,
                           const std::vector<std::string>& sets) {
  toml::table t;
  if (!preset.empty())
    t = preset_table(preset, presets::boundary_preset(preset), presets::boundary_preset_names(), "boundary");
  if (!file.empty()) merge_into(t, parse_toml_file(file));
  return finish_sweep_table(std::move(t), sets);
}

toml::table boundary_table_text(const std::string& preset, std::string_view text, std::string_view origin,
                                const std::vector<std::string>& sets) {
  toml::table t;
  if (!preset.empty())
    t = preset_table(preset, presets::boundary_preset(preset), presets::boundary_preset_names(), "boundary");
  merge_into(t, parse_toml(text, origin));
  return finish_sweep_table(std::move(t), sets);
}

toml::table sweep_part(const toml::table& doc) {
  toml::table t = doc;
  if (const toml::node* b = t.get("boundary"); b && !b->is_table())
    throw ConfigError("key 'boundary': must be a table");
  t.erase("boundary");
  return t;
}

}  // namespace podia
