#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

// Which command a WebSocket client's message is, by the topic of its client channel: the
// bridge's gate before a message is decoded (docs/operator-api.md, "Over the Foxglove WebSocket protocol").

/// An operator-API topic (rt/usar/operator/<kind>): JSON or the CDR a DDS writer would send.
struct OperatorTopic {
  CommandKind kind = CommandKind::kSelect;
};
/// A geometry_msgs/Twist for `robot` (Foxglove's Teleop panel: /<robot>/cmd_vel or rt/<robot>/cmd_vel).
struct TwistTopic {
  std::string robot;
};
/// A goal pose for the operator's selected robot (a 3D panel's pose tool).
struct GoalPoseTopic {};
/// Refused before decoding, `status` tells the client why; `counted`: a rejection in the
/// client's interaction counts (a topic that takes no messages), not just a wrong encoding.
struct RefusedTopic {
  std::string status;
  bool counted = false;
};
using ClientTopic = std::variant<OperatorTopic, TwistTopic, GoalPoseTopic, RefusedTopic>;

/// The command kind of an operator-API topic, if `topic` is one.
std::optional<CommandKind> operator_kind(std::string_view topic);

/// Classifies a client message on `topic` in `encoding` ("json", "cdr", ...).
ClientTopic classify_client_topic(std::string_view topic, std::string_view encoding);

/// Why a client message of `bytes` on `topic` is refused unread (more than `max_bytes`), if it is.
std::optional<std::string> oversized_message(std::string_view topic, std::size_t bytes, std::size_t max_bytes);

}  // namespace usar::bridge
