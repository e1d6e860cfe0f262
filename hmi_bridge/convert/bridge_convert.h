#pragma once

#include <usar_idl/alerts.h>
#include <usar_idl/behaviour.h>
#include <usar_idl/fleet.h>
#include <usar_idl/operator.h>
#include <usar_idl/victims.h>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "common/core/sim_time.h"
#include "hmi_bridge/core/commands.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/fleet_view.h"
#include "hmi_bridge/core/interaction_counter.h"
#include "hmi_bridge/core/json_commands.h"
#include "hmi_bridge/core/route_gate.h"
#include "hmi_bridge/core/victim_registry.h"

namespace usar::bridge {

namespace msg = usar_msgs::msg::dds_;

// IDL <-> core conversions of the bridge, one place each. Commands from DDS
// are converted with their enums range-checked: a malformed enum is a
// rejection with a reason, never a crash.

using Converted = std::variant<OperatorCommand, std::string>;  ///< the command, or why it is malformed

Converted from_msg(const msg::SelectRobot_& m);
Converted from_msg(const msg::JoystickCommand_& m);
Converted from_msg(const msg::WaypointCommand_& m);
Converted from_msg(const msg::BehaviourCommand_& m);
Converted from_msg(const msg::ModeCommand_& m);
Converted from_msg(const msg::EmergencyStop_& m);
Converted from_msg(const msg::VictimLabelCommand_& m);
Converted from_msg(const msg::AlertCommand_& m);

/// The IDL form of a validated command, to forward to the robot.

msg::SelectRobot_ to_msg(const SelectCommand& c);
msg::VictimLabelCommand_ to_msg(const LabelCommand& c);
msg::JoystickCommand_ to_msg(const JoystickCommand& c);
msg::WaypointCommand_ to_msg(const WaypointCommand& c);
msg::BehaviourCommand_ to_msg(const BehaviourCommand& c);
msg::ModeCommand_ to_msg(const ModeCommand& c);
msg::EmergencyStop_ to_msg(const EstopCommand& c);
msg::AlertCommand_ to_msg(const AlertCommand& c);

msg::CommandReply_ to_msg(const Reply& r, SimTime now);
Reply from_msg(const msg::CommandReply_& m);

/// Attention levels both ways (an out-of-range IDL value reads as ok).
Attention attention_from(msg::AttentionLevel_ a);
msg::AttentionLevel_ attention_to(Attention a);
/// One robot's line of FleetState_ (`online`: its status is recent).
msg::FleetRobot_ to_msg(const RobotSummary& r, bool online);

RobotKnowledge from_msg(const msg::BehaviourSet_& m);
msg::VictimRecord_ to_msg(const VictimRecord& r);
std::vector<Candidate> from_msg(const msg::VictimCandidates_& m);
msg::InteractionCounts_ to_msg(const InteractionCounter::Snapshot& s, SimTime now);

/// The header of a command message that could not be converted (to reply to it).
CommandHeader header_of(const msg::SelectRobot_& m);
template <class M>
CommandHeader header_of(const M& m) {
  return CommandHeader{m.command_id(), m.operator_id(), m.robot_id()};
}
CommandHeader header_of(const msg::VictimLabelCommand_& m);
CommandHeader header_of(const msg::AlertCommand_& m);

/// An operator-API message of `kind` in CDR (the bytes a DDS writer would send, e.g. a
/// Foxglove clientPublish with encoding "cdr"), decoded and converted, or why it was refused.
/// Never throws: bytes that do not decode are a JsonCommandError.
JsonCommand parse_operator_cdr(CommandKind kind, std::string_view payload);

/// The participant of the endpoint whose handle is `h` (a sample's publication_handle, a
/// matched status's last_subscription_handle): its GUID prefix.
ParticipantKey participant_of(const eprosima::fastrtps::rtps::InstanceHandle_t& h);

}  // namespace usar::bridge
