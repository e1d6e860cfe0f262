#pragma once

#include <usar_idl/operatorPubSubTypes.h>

#include <cstdint>

#include "common/dds/endpoint.h"
#include "hmi_bridge/core/commands.h"

namespace usar::trials {

/// The simulated operator's hands: one writer per operator API topic (rt/usar/operator/*),
/// the only topics it writes.
class CommandSender {
 public:
  explicit CommandSender(dds::Participant& p);

  /// Writes `c` on its operator API topic.
  void send(const bridge::OperatorCommand& c);
  /// Commands sent so far.
  std::uint64_t sent() const { return sent_; }

 private:
  dds::Writer<usar_msgs::msg::dds_::SelectRobot_PubSubType> select_;
  dds::Writer<usar_msgs::msg::dds_::JoystickCommand_PubSubType> joystick_;
  dds::Writer<usar_msgs::msg::dds_::WaypointCommand_PubSubType> waypoints_;
  dds::Writer<usar_msgs::msg::dds_::BehaviourCommand_PubSubType> behaviour_;
  dds::Writer<usar_msgs::msg::dds_::ModeCommand_PubSubType> mode_;
  dds::Writer<usar_msgs::msg::dds_::EmergencyStop_PubSubType> estop_;
  dds::Writer<usar_msgs::msg::dds_::VictimLabelCommand_PubSubType> label_;
  dds::Writer<usar_msgs::msg::dds_::AlertCommand_PubSubType> alert_;
  std::uint64_t sent_ = 0;
};

}  // namespace usar::trials
