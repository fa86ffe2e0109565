#pragma once
/// A boundary document (`podia boundary`): a sweep document (config/sweep_config.hpp) plus a
/// [boundary] table (config/boundary_keys.hpp). Only the input lives here; study/boundary.hpp
/// turns it into probes.
#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/boundary_keys.hpp"
#include "config/keys.hpp"

namespace podia {

/// The [boundary] table, resolved and checked.
struct BoundarySettings {
#define PODIA_BOUNDARY_MEMBER(key, type, def, ...) type key = def;
  PODIA_BOUNDARY_KEYS(PODIA_BOUNDARY_MEMBER)
#undef PODIA_BOUNDARY_MEMBER
};

/// Reads a [boundary] table (null: the defaults). An unknown key, a value outside its range and,
/// for `measure = "limits"`, a level outside [0, 1] are ConfigErrors naming `boundary.KEY`.
BoundarySettings resolve_boundary(const toml::table* table);

/// The name of a measure ("limits", "mean_p", ...).
std::string to_string(BoundaryMeasure m);

nlohmann::json to_json(const BoundarySettings& s);

/// The layered document of `podia boundary`: a boundary preset, then a file, then `--set`s (a
/// bare key means model.KEY), with the axes' written order recorded as `podia sweep` does.
toml::table boundary_table(const std::string& preset, const std::string& file,
                           const std::vector<std::string>& sets);
/// The same with the file's part given as TOML text (`origin` names it in errors): the library's
/// config given as a dict or a string.
toml::table boundary_table_text(const std::string& preset, std::string_view text, std::string_view origin,
                                const std::vector<std::string>& sets);

/// The document without its [boundary] table: what parse_sweep reads.
toml::table sweep_part(const toml::table& doc);

}  // namespace podia
