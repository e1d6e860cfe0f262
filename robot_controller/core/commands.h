#pragma once

#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

// Operator commands as plain types (the node converts the rt/usar/robot/*
// messages into these, once per message) and the controller's verdict.

/// Exactly one per command: accepted (with an optional note in `detail`), or
/// refused with a reason a person can read. Nothing changes when refused.
struct CommandResult {
  bool accepted = true;
  std::string reason;  ///< why it was refused; empty when accepted
  std::string detail;  ///< e.g. "not executed in mode autonomous", or the YAML of BEHAVIOUR_SAVE
  static CommandResult ok(std::string detail = {}) { return {true, {}, std::move(detail)}; }
  static CommandResult refused(std::string why) { return {false, std::move(why), {}}; }
};

/// Joystick (thesis 4.7.1): stick position, forward and left in [-1, 1], |(forward, left)| <= 1.
struct JoystickInput {
  double forward = 0.0;
  double left = 0.0;
  bool released = false;
};

struct WaypointInput {
  enum class Action { kAdd, kClear, kSetGain };
  Action action = Action::kAdd;
  std::vector<Vec2> points;  ///< world frame (kAdd)
  double gain = 0.0;         ///< kSetGain
};

struct ModeInput {
  enum class Action { kSetMode, kSetWeight, kSetOverride };
  Action action = Action::kSetMode;
  int mode = 0;              ///< a Mode value as received (validated: a wire enum may hold anything)
  double autonomy_weight = 0.0;
  bool override_on = false;
};

struct BehaviourInput {
  enum class Action { kSwitch, kAdd, kRemove, kAddSchema, kRemoveSchema, kSetParam, kSave, kLoad };
  Action action = Action::kSwitch;
  std::string behaviour;
  std::string schema;
  std::string schema_type;
  std::string param;
  double value = 0.0;
  /// kAdd with a document, kLoad: the parsed document (the node parses YAML).
  bool has_document = false;
  std::vector<BehaviourConfig> behaviours;
  std::string active;        ///< kLoad: the document's active behaviour
};

const char* behaviour_action_name(BehaviourInput::Action a);

}  // namespace usar::controller
