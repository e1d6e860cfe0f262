#include "intervention/core/recognisers/operator_neglect.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usar::intervention {

RecogniserTypeInfo OperatorNeglectRecogniser::type_info() {
  RecogniserTypeInfo t;
  t.type = "operator_neglect";
  t.description =
      "A robot in teleoperated or weighted mode with an open alert and no operator input for `neglect_s`: escalates "
      "that alert's severity one level (up to this recogniser's severity).";
  t.default_severity = Severity::kCritical;
  t.default_raise_after = 1;
  t.default_clear_after = 1;
  t.params = {
      {"neglect_s", 30.0, 1.0, 1e6, "s", "seconds without operator input while an alert is open"},
  };
  t.effect = RecogniserEffect::kEscalate;
  return t;
}

OperatorNeglectRecogniser::OperatorNeglectRecogniser(const ParamSet& p) : neglect_s_(p.get_or("neglect_s", 30)) {}

Verdict OperatorNeglectRecogniser::evaluate(const PerceptionMemory& m, const SharedKnowledge& shared) const {
  Verdict v;
  const ControllerLink& link = m.controller;
  if (!link.has_status || !link.alive || m.open_alerts.empty()) return v;
  if (link.mode != ControlMode::kTeleoperated && link.mode != ControlMode::kWeighted) return v;
  const SimTime now = std::max(shared.now, m.empty() ? SimTime{} : m.newest().stamp);
  // The status reported the input age at its own stamp; it has grown since.
  const double status_age = std::max(0.0, (now - link.last_status_stamp).seconds());
  const double input_age = link.operator_input_age < 0.0 || !std::isfinite(link.operator_input_age)
                               ? std::numeric_limits<double>::infinity()
                               : link.operator_input_age + status_age;
  double longest = 0.0;
  const OpenAlertRef* worst = nullptr;
  for (const OpenAlertRef& a : m.open_alerts) {
    const double waiting = std::min(input_age, std::max(0.0, (now - a.raised_at).seconds()));
    if (waiting < neglect_s_) continue;
    v.escalate.push_back(a.id);
    if (worst == nullptr || waiting > longest) {
      worst = &a;
      longest = waiting;
    }
  }
  if (worst == nullptr) return v;
  v.active = true;
  v.message = m.robot_id() + " is in " + control_mode_name(link.mode) + " mode and has waited " +
              format_number(std::round(longest)) + " s for the operator (" +
              (link.operator_input_age < 0.0 ? std::string("no operator input yet")
                                             : "last input " + format_number(std::round(input_age)) + " s ago") +
              ")";
  v.evidence = {{"waiting_s", longest},
                {"operator_input_age_s", std::isfinite(input_age) ? input_age : -1.0},
                {"alerts", static_cast<double>(v.escalate.size())}};
  return v;
}

}  // namespace usar::intervention
