#pragma once
/// The paper's cases (docs/model.md §2-3), written once as TOML and shared by the CLI, the tests
/// and the benchmarks (docs/design.md, rule 5). A preset is the model table a `--config` file or `--set`
/// then overrides.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace podia::presets {

/// The TOML text of a run preset (`podia simulate --preset`), or nothing for an unknown name.
std::optional<std::string_view> run_preset(std::string_view name);
/// The names of every run preset, in the paper's order (then the cases beyond it); the commands'
/// --help lists are these.
std::vector<std::string_view> run_preset_names();

/// The TOML text of a sweep preset (`podia sweep --preset`), or nothing for an unknown name.
std::optional<std::string_view> sweep_preset(std::string_view name);
/// The names of every sweep preset.
std::vector<std::string_view> sweep_preset_names();
/// The TOML text of a boundary preset (podia boundary), or nothing.
std::optional<std::string_view> boundary_preset(std::string_view name);
std::vector<std::string_view> boundary_preset_names();

/// A family's names joined with ", ": what the commands' --help and the unknown-preset errors list.
std::string joined(const std::vector<std::string_view>& names);

}  // namespace podia::presets
