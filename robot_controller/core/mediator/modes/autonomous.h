#pragma once

#include "robot_controller/core/mediator/mode_policy.h"

namespace usar::controller::modes {

/// Fully autonomous (thesis 3.4.2): the autonomous control system alone, with
/// the FSM picking the behaviour. The operator's joystick and waypoints are
/// not executed, and the behaviours run unchanged (thesis 5.4: "the behavior
/// and its schemas remained unchanged"), so live behaviour edits are refused.
inline ActionVector blend_autonomous(const BlendInputs& in) { return in.autonomy; }

inline constexpr ModePolicy kAutonomous{Mode::kAutonomous, "autonomous", true, true, false, false, false,
                                        &blend_autonomous};

}  // namespace usar::controller::modes
