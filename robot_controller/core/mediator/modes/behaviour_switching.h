#pragma once

#include "robot_controller/core/mediator/mode_policy.h"

namespace usar::controller::modes {

/// Manual behaviour switching (thesis 3.4.2, 4.7.3): "the operator switch[es]
/// through behaviors the agent is capable of, and the agent operates
/// autonomously using only the chosen behavior". The FSM is suspended: the
/// behaviour set's active behaviour (BEHAVIOUR_SWITCH) runs all the time.
/// Joystick input is not executed; queued waypoints guide move-to-goal.
inline ActionVector blend_behaviour_switching(const BlendInputs& in) { return in.autonomy; }

inline constexpr ModePolicy kBehaviourSwitching{Mode::kBehaviourSwitching, "behaviour_switching", false, true, false,
                                                true, true, &blend_behaviour_switching};

}  // namespace usar::controller::modes
