#pragma once

#include "robot_controller/core/mediator/mode_policy.h"

namespace usar::controller::modes {

/// Fully teleoperated (thesis 3.4.2): the operator's commands (joystick plus
/// waypoint manager) are executed directly; the robot does not move on its own,
/// so with no operator input it stands still. The autonomy still runs for the
/// status (what it would do), but never reaches the actuators.
inline ActionVector blend_teleoperated(const BlendInputs& in) { return in.operator_vector; }

inline constexpr ModePolicy kTeleoperated{Mode::kTeleoperated, "teleoperated", true, false, true, false, true,
                                          &blend_teleoperated};

}  // namespace usar::controller::modes
