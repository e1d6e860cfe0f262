#pragma once

#include "robot_controller/core/mediator/mode_policy.h"

namespace usar::controller::modes {

/// Manual behaviour weight modification (thesis 3.4.2, 4.7.3): the robot runs
/// autonomously (FSM included) while the operator sets the gains and
/// parameters of its motor schemas ("the agent still performs the behaviors
/// autonomously ... but the operator influences the behaviors without
/// explicitly controlling the agent"). Joystick input is not executed; queued
/// waypoints guide move-to-goal.
inline ActionVector blend_behaviour_weighting(const BlendInputs& in) { return in.autonomy; }

inline constexpr ModePolicy kBehaviourWeighting{Mode::kBehaviourWeighting, "behaviour_weighting", true, true, false,
                                                true, true, &blend_behaviour_weighting};

}  // namespace usar::controller::modes
