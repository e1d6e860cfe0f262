#pragma once

#include <usar_idl/builtin_interfaces.h>
#include <usar_idl/common.h>
#include <usar_idl/control.h>
#include <usar_idl/map.h>
#include <usar_idl/victims.h>

#include "common/core/geometry.h"
#include "common/core/occupancy_grid.h"
#include "common/core/robot_status.h"
#include "common/core/victims.h"
#include "common/core/sim_time.h"

namespace usar::dds {

// Conversions between core types and IDL types, written once.

builtin_interfaces::msg::dds_::Time_ to_msg(SimTime t);
SimTime from_msg(const builtin_interfaces::msg::dds_::Time_& t);

usar_msgs::msg::dds_::Pose2D_ to_msg(const Pose2D& p);
Pose2D from_msg(const usar_msgs::msg::dds_::Pose2D_& p);

usar_msgs::msg::dds_::Point2D_ to_point(const Vec2& v);
Vec2 from_msg(const usar_msgs::msg::dds_::Point2D_& p);

/// A reported mode both ways: a wire value outside the five reads as kUnknown,
/// and kUnknown goes out as a value outside them (kUnknownMode).
inline constexpr auto kUnknownMode = static_cast<usar_msgs::msg::dds_::Mode_>(255);
ControlMode from_msg(usar_msgs::msg::dds_::Mode_ m);
usar_msgs::msg::dds_::Mode_ to_msg(ControlMode m);

/// A robot's status as its readers use it (the controller fills the message).
RobotStatus from_msg(const usar_msgs::msg::dds_::RobotStatus_& m);

/// A grid's geometry both ways. A width or height beyond what GridGeometry
/// holds (INT_MAX cells) reads as 0, so the geometry is invalid (refused).
usar_msgs::msg::dds_::GridInfo_ to_msg(const GridGeometry& g);
GridGeometry from_msg(const usar_msgs::msg::dds_::GridInfo_& m);

/// Victim labels both ways (an out-of-range IDL value reads as unknown).
VictimLabel from_msg(usar_msgs::msg::dds_::VictimLabel_ l);
usar_msgs::msg::dds_::VictimLabel_ to_msg(VictimLabel l);

/// A registry record as its readers use it (the bridge writes the message).
RegistryRecord from_msg(const usar_msgs::msg::dds_::VictimRecord_& m);

/// When the bridge last changed a registry record (the later of first seen and
/// labelled): in lockstep, the start of the tick whose candidates decided it.
SimTime decided_at(const usar_msgs::msg::dds_::VictimRecord_& r);

}  // namespace usar::dds
