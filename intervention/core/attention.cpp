#include "intervention/core/attention.h"

namespace usar::intervention {

const char* attention_level_name(AttentionLevel l) {
  switch (l) {
    case AttentionLevel::kOk: return "ok";
    case AttentionLevel::kNeedsAttention: return "needs attention";
    case AttentionLevel::kOperatorInControl: return "operator in control";
    case AttentionLevel::kOffline: return "offline";
  }
  return "ok";
}

AttentionState assess_attention(const std::string& robot_id, const std::vector<const Alert*>& open_alerts,
                                bool controller_alive, bool operator_selected, SimTime now) {
  AttentionState s;
  s.robot_id = robot_id;
  s.stamp = now;
  const Alert* top = nullptr;
  const Alert* offline = nullptr;
  for (const Alert* a : open_alerts) {
    if (a == nullptr || !a->open()) continue;
    ++s.open_alerts;
    if (a->kind == "controller_offline" && offline == nullptr) offline = a;
    if (top == nullptr || a->severity > top->severity || (a->severity == top->severity && a->id < top->id)) top = a;
  }
  if (top != nullptr) {
    s.top_alert_id = top->id;
    s.top_severity = top->severity;
  }
  if (!controller_alive || offline != nullptr) {
    s.level = AttentionLevel::kOffline;
    s.message = offline != nullptr ? offline->message : robot_id + "'s controller lost DDS liveliness";
  } else if (operator_selected) {
    s.level = AttentionLevel::kOperatorInControl;
    s.message = "operator in control" + (top != nullptr ? "; open: " + top->message : std::string());
  } else if (top != nullptr) {
    s.level = AttentionLevel::kNeedsAttention;
    s.message = top->message;
  } else {
    s.level = AttentionLevel::kOk;
    s.message = "ok";
  }
  return s;
}

}  // namespace usar::intervention
