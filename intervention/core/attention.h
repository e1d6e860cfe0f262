#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/sim_time.h"
#include "intervention/core/alert_manager.h"

namespace usar::intervention {

/// What a console's robot tab shows (thesis 3.4.1, 3.5: the list of robots and their states).
enum class AttentionLevel { kOk, kNeedsAttention, kOperatorInControl, kOffline };

/// "ok", "needs attention", "operator in control", "offline".
const char* attention_level_name(AttentionLevel l);

struct AttentionState {
  std::string robot_id;
  AttentionLevel level = AttentionLevel::kOk;
  std::string message;
  std::uint64_t top_alert_id = 0;  ///< 0 = none
  Severity top_severity = Severity::kInfo;
  std::uint32_t open_alerts = 0;
  SimTime stamp;

  /// Same content (the stamp aside): publishing again would tell a console nothing.
  bool same_as(const AttentionState& o) const {
    return robot_id == o.robot_id && level == o.level && message == o.message && top_alert_id == o.top_alert_id &&
           top_severity == o.top_severity && open_alerts == o.open_alerts;
  }
};

/// The attention state of one robot, in this order of precedence:
///  1. offline: its controller's liveliness is lost, or a controller_offline alert is open;
///  2. operator in control: it is the operator's selected robot (the operator is already looking at it);
///  3. needs attention: it has an open alert (raised or acknowledged);
///  4. ok.
/// The top alert is the most severe open alert, the longest-waiting among equals.
AttentionState assess_attention(const std::string& robot_id, const std::vector<const Alert*>& open_alerts,
                                bool controller_alive, bool operator_selected, SimTime now);

}  // namespace usar::intervention
