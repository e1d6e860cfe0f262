#pragma once

#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/operator_commands.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

// Operator commands as plain types (common/core/operator_commands.h: the node converts the
// rt/usar/robot/* messages into these, once per message, with common/dds/command_convert.h)
// and the controller's verdict.

/// Exactly one per command: accepted (with an optional note in `detail`), or
/// refused with a reason a person can read. Nothing changes when refused.
struct CommandResult {
  bool accepted = true;
  std::string reason;  ///< why it was refused; empty when accepted
  std::string detail;  ///< e.g. "not executed in mode autonomous", or the YAML of BEHAVIOUR_SAVE
  static CommandResult ok(std::string detail = {}) { return {true, {}, std::move(detail)}; }
  static CommandResult refused(std::string why) { return {false, std::move(why), {}}; }
};

using usar::BehaviourAction;
using usar::JoystickInput;  // thesis 4.7.1
using usar::ModeAction;
using usar::ModeInput;
using usar::WaypointAction;
using usar::WaypointInput;

/// A behaviour command with its document parsed (the node parses the YAML: kAdd with a
/// document, kLoad).
struct BehaviourInput : BehaviourRequest {
  bool has_document = false;
  std::vector<BehaviourConfig> behaviours;
  std::string active;  ///< kLoad: the document's active behaviour
};

const char* behaviour_action_name(BehaviourAction a);

}  // namespace usar::controller
