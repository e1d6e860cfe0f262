#pragma once

#include "robot_controller/core/mediator/mode_policy.h"

namespace usar::controller::modes {

/// Weighted teleautonomy (thesis 3.4.2, 4.7.5): "the autonomous control signal
/// and the exterior control signal are weighted by the degree of autonomy set
/// by the operator and added to each other using vector addition":
///
///   blended = w * autonomy + (1 - w) * operator,   w = autonomy_weight in [0, 1]
///
/// so w = 1 is the autonomy alone and w = 0 the operator alone. An idle
/// operator (joystick released or stale, no waypoint queued) contributes
/// nothing; with mediator.idle_operator_full_autonomy (default) the autonomy
/// then drives alone instead of at w of its speed (docs/controller.md).
/// Queued waypoints also become move-to-goal's goal.
inline ActionVector blend_weighted(const BlendInputs& in) {
  if (!in.operator_active && in.idle_operator_full_autonomy) return in.autonomy;
  return in.autonomy.scaled(in.autonomy_weight) + in.operator_vector.scaled(1.0 - in.autonomy_weight);
}

inline constexpr ModePolicy kWeighted{Mode::kWeighted, "weighted", true, true, true, true, true, &blend_weighted};

}  // namespace usar::controller::modes
