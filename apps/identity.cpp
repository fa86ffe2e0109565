#include "apps/identity.hpp"

#include <algorithm>
#include <vector>

#include "io/io.hpp"
#include "podia_version.hpp"  // PODIA_VERSION, written at build time (apps/CMakeLists.txt)

namespace podia {

namespace fs = std::filesystem;

namespace {

std::string shorten(const nlohmann::json& v) {
  std::string s = v.is_null() ? "(absent)" : v.dump();
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

/// How a key of the identity reads to a user: the TOML key or flag that sets it.
std::string display_key(const std::string& path) {
  std::string p = path;
  for (const char* wrapper : {"sweep.", "boundary."})
    if (p.rfind(wrapper, 0) == 0) {
      p = p.substr(std::string(wrapper).size());
      break;
    }
  if (p.rfind("axes[", 0) == 0) {  // axes[mg].values -> sweep.mg
    const auto close = p.find(']');
    return "sweep." + p.substr(5, close - 5);
  }
  if (p == "states_per_cell") return "sweep.initial_states";
  if (p.rfind("initial_states", 0) == 0) return "sweep.initial_states_file (the states in it)";
  if (p == "precision") return "--precision";
  return p;
}

/// Keys compared first, so the message names what the user changed, not what follows from it
/// (more initial states also change `runs` and `cells`; a boundary's resolution, its
/// `grid_step` and `scan`).
const std::vector<std::string>& key_order() {
  static const std::vector<std::string> order = {
      "sweep",   "boundary", "initial_states",  "precision",  "podia_version",
      "model",   "axes",     "states_per_cell", "perturb",    "kind",
      "measure", "rule",     "level",           "resolution", "max_starts"};
  return order;
}

/// The first key where `now` differs from `was`, as "key: was X, now Y"; empty when they are
/// the same. Arrays of objects (the axes) are compared element by element, named by their
/// "name"; other arrays as a whole.
std::string first_difference(const nlohmann::json& was, const nlohmann::json& now, const std::string& at) {
  if (was.is_object() && now.is_object()) {
    std::vector<std::string> keys;
    for (const auto& k : key_order())
      if (was.contains(k) || now.contains(k)) keys.push_back(k);
    for (const auto* j : {&was, &now})
      for (auto it = j->begin(); it != j->end(); ++it)
        if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
    for (const auto& k : keys) {
      const nlohmann::json a = was.contains(k) ? was[k] : nlohmann::json(),
                           b = now.contains(k) ? now[k] : nlohmann::json();
      const std::string d = first_difference(a, b, at.empty() ? k : at + "." + k);
      if (!d.empty()) return d;
    }
    return "";
  }
  if (was.is_array() && now.is_array() && was.size() == now.size() && !was.empty() && was[0].is_object()) {
    for (std::size_t i = 0; i < was.size(); ++i) {
      const auto& n = now[i];
      const std::string name =
          n.contains("name") && n["name"].is_string() ? n["name"].get<std::string>() : std::to_string(i);
      const std::string d = first_difference(was[i], now[i], at + "[" + name + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (was == now) return "";
  return display_key(at) + ": was " + shorten(was) + ", now " + shorten(now);
}

/// The first input file whose recorded content differs, named with its path; empty if none.
std::string changed_input(const nlohmann::json& was, const nlohmann::json& now) {
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& w = was.contains("inputs") && was["inputs"].is_object() ? was["inputs"] : none;
  const nlohmann::json& n = now.contains("inputs") && now["inputs"].is_object() ? now["inputs"] : none;
  const auto hash = [](const nlohmann::json& in, const std::string& k) {
    return in.contains(k) && in[k].is_object() ? in[k].value("fnv1a64", std::string()) : std::string();
  };
  const auto file = [](const nlohmann::json& in, const std::string& k) {
    return in.contains(k) && in[k].is_object() ? in[k].value("file", std::string()) : std::string();
  };
  for (const auto* j : {&n, &w})
    for (auto it = j->begin(); it != j->end(); ++it) {
      const std::string& k = it.key();
      const std::string a = hash(w, k), b = hash(n, k);
      if (a == b) continue;
      if (b.empty()) return k + " '" + file(w, k) + "': was an input when the work began, now is none";
      if (a.empty()) return k + " '" + file(n, k) + "': was not an input when the work began";
      return k + " '" + file(n, k) + "': its content changed since the work began (FNV-1a 64 was " + a +
             ", now " + b + ")";
    }
  return "";
}

}  // namespace

nlohmann::json work_identity(const std::string& wrapper, nlohmann::json spec_json, const SweepConfig& grid,
                             const std::string& precision) {
  // where the inputs were read from does not matter, what they hold does ("inputs")
  spec_json.erase("initial_states_file");
  if (spec_json.contains("model") && spec_json["model"].is_object()) spec_json["model"].erase("profile_file");
  nlohmann::json j = {{"podia_version", PODIA_VERSION}, {"precision", precision}, {wrapper, spec_json}};
  if (!grid.state_theta.empty()) j["initial_states"] = {{"theta", grid.state_theta}, {"y0", grid.state_y0}};
  j["inputs"] = grid.inputs;
  return j;
}

nlohmann::json read_identity(const fs::path& p, const std::string& what) {
  const std::string text = io::read_input(p, "the identity file", io::kConfigBytes);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw ConfigError("--resume: " + p.string() + " is not a podia identity file (damaged?); cannot check " +
                      what);
  }
}

std::string identity_difference(const nlohmann::json& was, const nlohmann::json& now) {
  nlohmann::json a = was, b = now;
  a.erase("inputs");
  b.erase("inputs");
  const std::string d = first_difference(a, b, "");
  return d.empty() ? changed_input(was, now) : d;
}

}  // namespace podia
