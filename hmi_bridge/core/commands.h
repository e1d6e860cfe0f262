#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/operator_commands.h"
#include "common/core/victims.h"
#include "robot_controller/core/controller_config.h"

namespace usar::bridge {

// Operator commands as plain types (the node converts the IDL types of
// idl/usar_msgs/operator.idl into these once, refusing malformed enums there). The robot
// commands' actions, and their conversion, are the controller's too (common/core/operator_commands.h).

using usar::BehaviourAction;
using usar::ModeAction;
using usar::WaypointAction;

enum class CommandKind { kSelect, kJoystick, kWaypoints, kBehaviour, kMode, kEstop, kLabel, kAlert };

/// Stable name of a kind ("joystick", ...), used in replies and counts.
const char* kind_name(CommandKind k);

struct CommandHeader {
  std::string command_id;
  std::string operator_id;
  std::string robot_id;
};

struct SelectCommand {
  CommandHeader h;
};

struct JoystickCommand {
  CommandHeader h;
  double forward = 0.0;  ///< [-1, 1]
  double left = 0.0;     ///< [-1, 1]
  bool released = false;
};

struct WaypointCommand {
  CommandHeader h;
  WaypointAction action = WaypointAction::kAdd;
  std::vector<Vec2> points;
  double gain = 0.0;
};

struct BehaviourCommand {
  CommandHeader h;
  BehaviourAction action = BehaviourAction::kSwitch;
  std::string behaviour;
  std::string schema;
  std::string schema_type;
  std::string param;
  double value = 0.0;
  std::string document;
};

struct ModeCommand {
  CommandHeader h;
  ModeAction action = ModeAction::kSetMode;
  controller::Mode mode = controller::Mode::kWeighted;
  double autonomy_weight = 0.0;
  bool override_on = false;
};

struct EstopCommand {
  CommandHeader h;  ///< robot_id "*" = every robot
  bool engage = true;
};

struct LabelCommand {
  CommandHeader h;
  std::uint32_t victim_id = 0;
  VictimLabel label = VictimLabel::kUnknown;
};

struct AlertCommand {
  CommandHeader h;
  std::uint64_t alert_id = 0;
  bool acknowledge = true;  ///< false: resolve
  std::string note;
};

using OperatorCommand = std::variant<SelectCommand, JoystickCommand, WaypointCommand, BehaviourCommand, ModeCommand,
                                     EstopCommand, LabelCommand, AlertCommand>;

const CommandHeader& header(const OperatorCommand& c);
CommandKind kind_of(const OperatorCommand& c);

/// The interaction a command counts as (thesis 5.5 counted waypoints created,
/// waypoint gain changes and waypoint resets; every kind is counted here):
/// "waypoint_add", "waypoint_clear", "waypoint_gain", "joystick",
/// "behaviour_switch", "schema_add", "param_set", "mode_set", "weight_set", ...
std::string interaction_kind(const OperatorCommand& c);

/// One reply per command (accepted, or rejected with a reason).
struct Reply {
  std::string command_id;
  std::string operator_id;
  std::string command_kind;
  std::string robot_id;
  bool accepted = false;
  std::string reason;
  std::string detail;
  std::string interaction;  ///< interaction_kind() of the command (bridge-internal, not sent)
};

/// A reply for `c` (its ids, kind, robot and interaction kind).
Reply accept(const OperatorCommand& c, std::string detail = {});
/// A geometry_msgs/Twist as a joystick: forward = vx / max_linear, left = wz /
/// max_angular, each clamped to [-1, 1] and scaled into the unit disc;
/// released when both are zero. Non-finite input is passed through for the
/// validator to refuse.
JoystickCommand twist_to_joystick(CommandHeader h, double vx, double wz, double max_linear, double max_angular);
Reply reject(const OperatorCommand& c, std::string reason);

/// How a replayed verdict's reason begins (a re-send of an answered command id,
/// docs/operator-api.md "Command ids"): then the first reply's reason, or "accepted before".
inline constexpr const char* kReplayPrefix = "replay: ";
/// `verdict` as the reply to a re-send of its id: the same status, kind, robot and detail; the
/// reason kReplayPrefix followed by the verdict's reason, or by "accepted before; not applied again".
Reply as_replay(Reply verdict);
/// Whether `r` is a replayed verdict (its reason begins with kReplayPrefix).
bool is_replay(const Reply& r);

}  // namespace usar::bridge
