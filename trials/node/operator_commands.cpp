#include "trials/node/operator_commands.h"

#include <type_traits>
#include <variant>

#include "common/dds/topics.h"
#include "hmi_bridge/convert/bridge_convert.h"

namespace usar::trials {

CommandSender::CommandSender(dds::Participant& p)
    : select_(p, dds::topic::kOpSelect),
      joystick_(p, dds::topic::kOpJoystick),
      waypoints_(p, dds::topic::kOpWaypoints),
      behaviour_(p, dds::topic::kOpBehaviour),
      mode_(p, dds::topic::kOpMode),
      estop_(p, dds::topic::kOpEstop),
      label_(p, dds::topic::kOpLabel),
      alert_(p, dds::topic::kOpAlert) {}

void CommandSender::send(const bridge::OperatorCommand& c) {
  ++sent_;
  std::visit(
      [&](const auto& cmd) {
        using T = std::decay_t<decltype(cmd)>;
        if constexpr (std::is_same_v<T, bridge::SelectCommand>) select_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::JoystickCommand>) joystick_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::WaypointCommand>) waypoints_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::BehaviourCommand>) behaviour_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::ModeCommand>) mode_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::EstopCommand>) estop_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::LabelCommand>) label_.write(bridge::to_msg(cmd));
        else if constexpr (std::is_same_v<T, bridge::AlertCommand>) alert_.write(bridge::to_msg(cmd));
      },
      c);
}

}  // namespace usar::trials
