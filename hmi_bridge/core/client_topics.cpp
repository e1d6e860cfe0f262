#include "hmi_bridge/core/client_topics.h"

#include <utility>

#include "common/dds/topics.h"
#include "hmi_bridge/core/json_commands.h"

namespace usar::bridge {

std::optional<CommandKind> operator_kind(std::string_view topic) {
  namespace t = dds::topic;
  static const std::pair<std::string_view, CommandKind> kTopics[] = {
      {t::kOpSelect, CommandKind::kSelect},       {t::kOpJoystick, CommandKind::kJoystick},
      {t::kOpWaypoints, CommandKind::kWaypoints}, {t::kOpBehaviour, CommandKind::kBehaviour},
      {t::kOpMode, CommandKind::kMode},           {t::kOpEstop, CommandKind::kEstop},
      {t::kOpLabel, CommandKind::kLabel},         {t::kOpAlert, CommandKind::kAlert}};
  for (const auto& [name, kind] : kTopics)
    if (name == topic) return kind;
  return std::nullopt;
}

ClientTopic classify_client_topic(std::string_view topic, std::string_view encoding) {
  const std::string quoted = "topic '" + std::string(topic) + "'";
  if (const auto kind = operator_kind(topic)) return OperatorTopic{*kind};
  if (encoding != "json") return RefusedTopic{quoted + " accepts JSON only", false};
  // Standard panels: Foxglove's Teleop (Twist on /<robot>/cmd_vel, or the DDS name
  // rt/<robot>/cmd_vel) and a 3D panel's pose tool.
  std::string robot = robot_of_topic(topic, "cmd_vel");
  if (robot.empty() && topic.substr(0, 3) == "rt/") robot = robot_of_topic(topic.substr(2), "cmd_vel");
  if (!robot.empty()) return TwistTopic{robot};
  if (topic == "/goal_pose" || topic == "/move_base_simple/goal" || topic == dds::topic::kRosGoalPose)
    return GoalPoseTopic{};
  return RefusedTopic{"message on '" + std::string(topic) + "' refused: " + quoted +
                          " does not accept client messages (accepted: the operator topics, /<robot>/cmd_vel, /goal_pose)",
                      true};
}

std::optional<std::string> oversized_message(std::string_view topic, std::size_t bytes, std::size_t max_bytes) {
  if (bytes <= max_bytes) return std::nullopt;
  return "message on '" + std::string(topic) + "' is " + std::to_string(bytes) + " bytes; at most " +
         std::to_string(max_bytes) + " allowed";
}

}  // namespace usar::bridge
