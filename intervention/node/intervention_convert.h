#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>
#include <usar_idl/alerts.h>
#include <usar_idl/control.h>
#include <usar_idl/fleet.h>
#include <usar_idl/operator.h>
#include <usar_idl/sensors.h>
#include <usar_idl/sim.h>
#include <usar_idl/victims.h>

#include <string>

#include "intervention/core/intervention_service.h"

namespace usar::intervention {

// IDL <-> core conversions of the intervention service, once per message.

namespace msg = usar_msgs::msg::dds_;

FrameInput from_msg(const msg::SensorFrame_& m);
CommandInput from_msg(const msg::VelocityCommand_& m);
SimStateInput from_msg(const msg::SimRobotState_& m);
CandidatesInput from_msg(const msg::VictimCandidates_& m);
ClockInput from_msg(const msg::SimClock_& m);
FleetInput from_msg(const msg::FleetState_& m);
AlertCommandInput from_msg(const msg::AlertCommand_& m);


msg::Alert_ to_msg(const Alert& a);
msg::AttentionState_ to_msg(const AttentionState& s);
msg::CommandReply_ to_msg(const CommandReplyOutput& r);
msg::AlertSeverity_ to_msg(Severity s);

/// A DDS writer's identity (its GUID) as 32 hex digits, from a publication handle.
std::string writer_id(const eprosima::fastrtps::rtps::InstanceHandle_t& h);

}  // namespace usar::intervention
