#pragma once

#include <usar_idl/operator.h>

#include <optional>

#include "common/core/operator_commands.h"

namespace usar::dds {

// The operator's robot commands between their messages and plain types, written once (the
// bridge and the controller both use these). The header (command, operator and robot ids) is
// each side's own. A wire enum may hold any value: an unknown action gives nullopt, and each
// side refuses it with its own reason.

JoystickInput from_msg(const usar_msgs::msg::dds_::JoystickCommand_& m);
std::optional<WaypointInput> from_msg(const usar_msgs::msg::dds_::WaypointCommand_& m);
/// The mode as received (ModeInput::mode: -1 when too large), whatever the action.
std::optional<ModeInput> from_msg(const usar_msgs::msg::dds_::ModeCommand_& m);
std::optional<BehaviourRequest> from_msg(const usar_msgs::msg::dds_::BehaviourCommand_& m);

/// The messages without their header. A ModeInput's mode must be one of the five.
usar_msgs::msg::dds_::JoystickCommand_ to_msg(const JoystickInput& c);
usar_msgs::msg::dds_::WaypointCommand_ to_msg(const WaypointInput& c);
usar_msgs::msg::dds_::ModeCommand_ to_msg(const ModeInput& c);
usar_msgs::msg::dds_::BehaviourCommand_ to_msg(const BehaviourRequest& c);

}  // namespace usar::dds
