#pragma once

#include "common/core/perception.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// Maps an action vector to a differential-drive command (thesis 3.2: "the
/// agent interprets an action vector as an instruction to its motors").
///
///   s = min(1, M / full_speed_magnitude)          speed scale from the urgency
///   e = orientation                               heading error, rad
///   |e| <= pi/2:  linear  = max_linear  * s * cos(e)
///                 angular = max_angular * s * clamp(2e/pi, -1, 1)
///   |e| >  pi/2:  linear  = 0, angular = max_angular * s * sign(e)
///                 (turn in place towards it: the laser sees only the front half)
///
/// The zero vector gives exactly zero. Non-finite input gives zero (callers
/// refuse such input before it gets here; this is the last line of defence).
Velocity to_velocity(const ActionVector& v, const DriveConfig& cfg);

}  // namespace usar::controller
