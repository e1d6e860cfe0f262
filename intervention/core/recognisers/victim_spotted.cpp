#include "intervention/core/recognisers/victim_spotted.h"

#include <cmath>

namespace usar::intervention {

RecogniserTypeInfo VictimSpottedRecogniser::type_info() {
  RecogniserTypeInfo t;
  t.type = "victim_spotted";
  t.description =
      "An object of interest within `max_range_m` that no registry label (within `match_distance_m`) covers yet.";
  t.default_severity = Severity::kInfo;
  t.default_raise_after = 2;
  t.default_clear_after = 20;
  t.default_hold_off_s = 60.0;
  t.params = {
      {"max_range_m", 8.0, 0.0, 100.0, "m", "only objects this close to the robot"},
      {"match_distance_m", 0.5, 0.0, 10.0, "m", "a registry label this close to the object covers it"},
      {"stale_s", 1.0, 0.1, 3600.0, "s", "candidate lists older than this are ignored"},
      {"classify_range_m", 3.0, 0.0, 100.0, "m",
       "the operator can tell a real victim from a negative one this close: an object that comes this close is news"},
  };
  return t;
}

VictimSpottedRecogniser::VictimSpottedRecogniser(const ParamSet& p)
    : max_range_(p.get_or("max_range_m", 8.0)),
      match_distance_(p.get_or("match_distance_m", 0.5)),
      stale_(SimTime::from_seconds(p.get_or("stale_s", 1.0))),
      classify_range_(p.get_or("classify_range_m", 3.0)) {}

bool VictimSpottedRecogniser::changed(const std::vector<Evidence>& before, const Verdict& now) const {
  auto value = [](const std::vector<Evidence>& ev, const char* name) {
    for (const Evidence& e : ev)
      if (e.name == name) return e.value;
    return std::nan("");
  };
  const double bx = value(before, "x_m"), by = value(before, "y_m"), br = value(before, "range_m");
  const double nx = value(now.evidence, "x_m"), ny = value(now.evidence, "y_m"), nr = value(now.evidence, "range_m");
  if (!std::isfinite(bx) || !std::isfinite(by) || !std::isfinite(nx) || !std::isfinite(ny)) return true;
  if (std::hypot(nx - bx, ny - by) > match_distance_) return true;             // another object
  return nr <= classify_range_ && !(br <= classify_range_);                   // it came within classification range
}

Verdict VictimSpottedRecogniser::evaluate(const PerceptionMemory& m, const SharedKnowledge& shared) const {
  Verdict v;
  if (!m.has_objects || m.empty()) return v;
  if (m.newest().stamp - m.objects_stamp > stale_) return v;
  const ObjectOfInterest* nearest = nullptr;
  int unlabelled = 0;
  for (const ObjectOfInterest& o : m.objects_of_interest) {
    if (!std::isfinite(o.range) || !std::isfinite(o.position.x()) || !std::isfinite(o.position.y())) continue;
    if (o.range > max_range_) continue;
    bool labelled = false;
    for (const auto& [id, victim] : shared.registry) {
      if (victim.label != VictimLabel::kUnknown && (victim.position - o.position).norm() <= match_distance_) {
        labelled = true;
        break;
      }
    }
    if (labelled) continue;
    ++unlabelled;
    if (nearest == nullptr || o.range < nearest->range) nearest = &o;
  }
  if (nearest == nullptr) return v;
  auto r1 = [](double x) { return format_number(std::round(x * 10) / 10); };
  std::string thinks;
  if (nearest->classified == VictimLabel::kReal) thinks = " (the robot thinks it is a real victim)";
  if (nearest->classified == VictimLabel::kNegative) thinks = " (the robot thinks it is not a victim)";
  v.active = true;
  v.message = m.robot_id() + " has spotted an unlabelled object of interest at (" + r1(nearest->position.x()) + ", " +
              r1(nearest->position.y()) + "), " + r1(nearest->range) + " m away" + thinks +
              (unlabelled > 1 ? " and " + std::to_string(unlabelled - 1) + " more" : std::string()) +
              "; bring it within 3 m to tell a real victim from a negative one, then label it";
  v.evidence = {{"x_m", nearest->position.x()},
                {"y_m", nearest->position.y()},
                {"range_m", nearest->range},
                {"bearing_rad", nearest->bearing},
                {"unlabelled", static_cast<double>(unlabelled)}};
  return v;
}

}  // namespace usar::intervention
