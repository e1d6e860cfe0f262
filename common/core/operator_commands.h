#pragma once

#include <string>
#include <vector>

#include "common/core/geometry.h"

namespace usar {

// The operator's robot commands (idl/usar_msgs/operator.idl) as plain types, without their
// header (command, operator and robot ids): the bridge converts the operator's messages into
// these and forwards them on rt/usar/robot/*, the controller converts them back. One conversion
// each, in common/dds/command_convert.h. Validation is each side's own: the bridge refuses what
// it refuses (hmi_bridge/core), the controller checks what it checks (robot_controller/core).

/// Joystick (thesis 4.7.1): stick position, forward and left in [-1, 1], |(forward, left)| <= 1.
struct JoystickInput {
  double forward = 0.0;
  double left = 0.0;
  bool released = false;
};

enum class WaypointAction { kAdd, kClear, kSetGain };
struct WaypointInput {
  WaypointAction action = WaypointAction::kAdd;
  std::vector<Vec2> points;  ///< world frame (kAdd)
  double gain = 0.0;         ///< kSetGain
};

enum class ModeAction { kSetMode, kSetWeight, kSetOverride };
struct ModeInput {
  ModeAction action = ModeAction::kSetMode;
  /// A mediator mode's value (0 autonomous .. 4 behaviour weighting, controller::Mode) as
  /// received, -1 for one too large to hold: a wire enum may hold anything (validated where used).
  int mode = 0;
  double autonomy_weight = 0.0;  ///< kSetWeight, the autonomy slider, [0, 1]
  bool override_on = false;      ///< kSetOverride: operator commands unquestioned
};

enum class BehaviourAction { kSwitch, kAdd, kRemove, kAddSchema, kRemoveSchema, kSetParam, kSave, kLoad };
struct BehaviourRequest {
  BehaviourAction action = BehaviourAction::kSwitch;
  std::string behaviour;
  std::string schema;       ///< a schema instance's name
  std::string schema_type;  ///< kAddSchema
  std::string param;        ///< kSetParam: "gain" or a parameter's name
  double value = 0.0;       ///< kSetParam
  std::string document;     ///< kAdd (optional), kLoad: YAML
};

}  // namespace usar
