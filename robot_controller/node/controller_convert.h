#pragma once

#include <usar_idl/control.h>
#include <usar_idl/sensors.h>

#include <string>

#include "common/core/perception.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

// Core <-> IDL conversions of the controller node.

void from_sensor_frame(const usar_msgs::msg::dds_::SensorFrame_& m, Perception& out);

void fill_command(const std::string& robot_id, Tick tick, SimTime stamp, const Velocity& v,
                  usar_msgs::msg::dds_::VelocityCommand_& out);

usar_msgs::msg::dds_::Mode_ to_msg(Mode m);
usar_msgs::msg::dds_::ActionVector_ to_msg(const ActionVector& v);

/// Fills the robot's status, reusing the message's storage.
void fill_status(const std::string& robot_id, Tick tick, SimTime stamp, const Pose2D& pose, const ControllerConfig& cfg,
                 const std::string& behaviour, const TickOutput& out, double sensor_age, std::uint32_t compute_us,
                 usar_msgs::msg::dds_::RobotStatus_& status);

}  // namespace usar::controller
