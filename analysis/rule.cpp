// Serialisation of the windows and the failure rule (docs/model.md §4), so results record them:
// one JSON key per key of the lists in rule.hpp (sample_dt, the run's, is recorded with the
// windows too).
#include "analysis/rule.hpp"

namespace podia::analysis {

nlohmann::json to_json(const Windows& w) {
  nlohmann::json j;
#define PODIA_TO_JSON(key, ...) j[#key] = w.key;
  PODIA_WINDOW_KEYS(PODIA_TO_JSON)
#undef PODIA_TO_JSON
  j["sample_dt"] = w.sample_dt;
  return j;
}

nlohmann::json to_json(const Rule& r) {
  nlohmann::json j;
#define PODIA_TO_JSON(key, ...) j[#key] = r.key;
  PODIA_RULE_KEYS(PODIA_TO_JSON)
#undef PODIA_TO_JSON
  return j;
}

void to_json(nlohmann::json& j, const Windows& w) { j = to_json(w); }
void to_json(nlohmann::json& j, const Rule& r) { j = to_json(r); }

void from_json(const nlohmann::json& j, Windows& w) {
  const Windows d;
#define PODIA_FROM_JSON(key, ...) w.key = j.value(#key, d.key);
  PODIA_WINDOW_KEYS(PODIA_FROM_JSON)
#undef PODIA_FROM_JSON
  w.sample_dt = j.value("sample_dt", d.sample_dt);
}

void from_json(const nlohmann::json& j, Rule& r) {
  const Rule d;
#define PODIA_FROM_JSON(key, ...) r.key = j.value(#key, d.key);
  PODIA_RULE_KEYS(PODIA_FROM_JSON)
#undef PODIA_FROM_JSON
}

}  // namespace podia::analysis
