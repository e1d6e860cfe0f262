#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"

namespace usar {

/// The mediator mode a controller reports (thesis 3.4.2); kUnknown for a
/// reported value outside the five (a malformed sample).
enum class ControlMode { kUnknown, kAutonomous, kTeleoperated, kWeighted, kBehaviourSwitching, kBehaviourWeighting };

/// "autonomous", "teleoperated", "weighted", "behaviour_switching", "behaviour_weighting", "unknown".
const char* control_mode_name(ControlMode m);

/// A robot's status after a tick (RobotStatus_, rt/usar/status) as the programs
/// that read it use it: the bridge's fleet view, the intervention service, the
/// simulated operator, the launcher's monitor. Converted from the message once
/// (common/dds/convert.h); the controller fills the message from its core.
struct RobotStatus {
  std::string robot_id;
  Tick tick = 0;       ///< the sensor tick the status answers
  SimTime stamp;
  Pose2D pose;         ///< as the controller perceives it, world frame
  ControlMode mode = ControlMode::kUnknown;
  std::string behaviour;
  std::string fsm_state;
  double linear = 0.0;   ///< m/s, the command sent
  double angular = 0.0;  ///< rad/s
  std::string stop_reason;     ///< empty unless stopped
  std::vector<Vec2> waypoints;  ///< queued, next first
  std::uint32_t map_seq = 0;    ///< seq of the robot's newest map update when it sent this
  double operator_input_age = -1.0;  ///< s since the last operator input; < 0 = never
};

}  // namespace usar
