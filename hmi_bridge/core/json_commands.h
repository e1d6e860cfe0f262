#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>

#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

/// A command parsed from JSON published by a WebSocket client (Foxglove
/// clientPublish with encoding "json"), or why it was refused.
struct JsonCommandError {
  std::string reason;
};
using JsonCommand = std::variant<OperatorCommand, JsonCommandError>;

/// A command of kind `kind` as a JSON object whose fields are the IDL struct's
/// fields (idl/usar_msgs/operator.idl); enums may be given as their IDL names
/// (WAYPOINT_ADD), short names (add) or numbers. Unknown fields, wrong types and
/// unknown enum values are refused with the reason. (The node maps each
/// operator topic to its kind.)
JsonCommand parse_operator_json(CommandKind kind, std::string_view json);

/// `c` as the JSON object parse_operator_json(kind_of(c), ...) reads back into the same command:
/// every field of its IDL struct by its IDL name, enums by their IDL names (a value without one,
/// as its number). The canonical form of a command (command_digest() hashes it).
nlohmann::json operator_command_json(const OperatorCommand& c);

/// A geometry_msgs/Twist in JSON (e.g. from Foxglove's Teleop panel) as the
/// joystick of the robot in `h` (twist_to_joystick()).
JsonCommand parse_twist_json(std::string_view json, CommandHeader h, double max_linear, double max_angular);

/// A geometry_msgs/PoseStamped in JSON (a 3D panel's pose tool) as a waypoint
/// for the robot in `h` (refused if no robot is selected).
JsonCommand parse_goal_pose_json(std::string_view json, CommandHeader h);

/// The robot of a Foxglove-style per-robot topic "/<robot>/<leaf>", or "".
std::string robot_of_topic(std::string_view topic, std::string_view leaf);

}  // namespace usar::bridge
