// Serialisation of the windows and the failure rule (MODEL.md §4), so results record them.
#include "analysis/rule.hpp"

namespace podia::analysis {

nlohmann::json to_json(const Windows& w) {
  return {{"metric_from", w.metric_from},     {"metric_to", w.metric_to},
          {"spectrum_from", w.spectrum_from}, {"spectrum_to", w.spectrum_to},
          {"stroke_from", w.stroke_from},     {"stroke_to", w.stroke_to},
          {"sample_dt", w.sample_dt},         {"order_eps", w.order_eps}};
}

nlohmann::json to_json(const Rule& r) {
  return {{"stall_speed", r.stall_speed}, {"beta_max", r.beta_max}, {"bounce_p", r.bounce_p}};
}

void to_json(nlohmann::json& j, const Windows& w) { j = to_json(w); }
void to_json(nlohmann::json& j, const Rule& r) { j = to_json(r); }

void from_json(const nlohmann::json& j, Windows& w) {
  const Windows d;
  w.metric_from = j.value("metric_from", d.metric_from);
  w.metric_to = j.value("metric_to", d.metric_to);
  w.spectrum_from = j.value("spectrum_from", d.spectrum_from);
  w.spectrum_to = j.value("spectrum_to", d.spectrum_to);
  w.stroke_from = j.value("stroke_from", d.stroke_from);
  w.stroke_to = j.value("stroke_to", d.stroke_to);
  w.sample_dt = j.value("sample_dt", d.sample_dt);
  w.order_eps = j.value("order_eps", d.order_eps);
}

void from_json(const nlohmann::json& j, Rule& r) {
  const Rule d;
  r.stall_speed = j.value("stall_speed", d.stall_speed);
  r.beta_max = j.value("beta_max", d.beta_max);
  r.bounce_p = j.value("bounce_p", d.bounce_p);
}

}  // namespace podia::analysis
