#pragma once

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

/// The operator-API topics accept JSON objects whose fields are the IDL
/// struct's fields (idl/usar_msgs/operator.idl); enums may be given as their
/// IDL names ("WAYPOINT_ADD"), short names ("add") or numbers. Unknown fields,
/// wrong types and unknown enum values are refused with the reason.
/// `topic` is the operator topic, e.g. "rt/usar/operator/waypoints".
JsonCommand parse_operator_json(std::string_view topic, std::string_view json);

/// True if `topic` is one of the operator-API command topics.
bool is_operator_topic(std::string_view topic);

/// ROS 2 / Foxglove standard messages a client may publish:
///  - geometry_msgs/Twist on "/<robot>/cmd_vel" (Foxglove's Teleop panel) ->
///    joystick forward = linear.x / max_linear, left = angular.z / max_angular,
///    scaled into the unit disc;
///  - geometry_msgs/PoseStamped on "/goal_pose" or "/move_base_simple/goal"
///    (a 3D panel's pose tool) -> a waypoint for `selected_robot`.
/// `operator_id` and `command_id` are supplied by the caller.
JsonCommand parse_standard_json(std::string_view topic, std::string_view json, const std::string& operator_id,
                                const std::string& command_id, const std::string& selected_robot, double max_linear,
                                double max_angular);

/// The robot named by a "/<robot>/cmd_vel" or "rt/<robot>/cmd_vel" topic, or "".
std::string cmd_vel_robot(std::string_view topic);

}  // namespace usar::bridge
