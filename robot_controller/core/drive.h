#pragma once

#include "common/core/perception.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// Maps an action vector to a differential-drive command (thesis 3.2: "the
/// agent will interpret an action vector as an instruction to its motors";
/// the thesis does not say how, so this is our definition):
///
///   s = min(1, M / full_speed_magnitude)     speed scale from the urgency M
///   e = orientation (rad, + = left)          the direction the vector asks for
///
///   |e| <= pi/2 (ahead):  linear  = max_linear  * s * cos(e)
///                         angular = max_angular * s * (2 e / pi)
///   |e| >  pi/2 (behind), forward mode:
///                         linear  = 0
///                         angular = max_angular * s * sign(e)   turn in place towards it
///   |e| >  pi/2, reverse mode (the operator pulled the joystick back):
///                         linear  = max_linear  * s * cos(e)    (< 0: backwards)
///                         angular = max_angular * s * (2 (e - pi sign(e)) / pi)
///                         the rear swings towards the vector, as a car reversing
///
/// With drive.speed = magnitude (the thesis profile), the vector is executed as
/// the thesis describes it: "the direction and speed that the action should
/// execute" (4.6), the rotation from the orientation and the forward motion
/// "directly associated with the urgency" (3.2):
///
///   any e, forward mode:  linear  = max_linear  * s
///                         angular = max_angular * clamp(2 e / pi, -1, 1)
///
/// (the turn does not shrink with the urgency, so a waypoint vector that fades
/// near its waypoint slows the robot while it still turns: it converges
/// instead of circling the waypoint);
/// a robot whose avoidance points back at a wall right ahead keeps driving
/// forward while it turns, and can run into it (5.6: "once autonomous agents
/// rendered themselves immobile by driving into a wall"). Reverse mode is the
/// same in both.
///
/// So a vector straight ahead with M >= full_speed_magnitude (move-ahead's gain
/// of 30 alone) drives at full speed; one at 90 deg turns in place; the robot
/// never drives blind into the half its laser cannot see unless the operator
/// asks. The zero vector gives exactly zero. Non-finite input gives zero
/// (callers refuse such input before it gets here; this is the last line of defence).
Velocity to_velocity(const ActionVector& v, const DriveConfig& cfg, bool reverse = false);

/// to_velocity() with one piece of memory, for the control loop: a vector
/// pointing nearly straight behind (within drive.turn_hysteresis_deg of
/// +-180 deg) keeps the turn-in-place direction of the previous cycle, so a
/// vector that wobbles across +-180 deg (e.g. a goal behind the robot and an
/// obstacle beside it) does not make the robot twitch left and right on the spot.
class DriveMapper {
 public:
  explicit DriveMapper(const DriveConfig& cfg) : cfg_(cfg) {}
  /// Called in the control loop once per cycle.
  Velocity map(const ActionVector& v, bool reverse);
  void reset() { last_turn_ = 0; }

 private:
  DriveConfig cfg_;
  int last_turn_ = 0;  ///< +1 left, -1 right, 0 not turning in place
};

}  // namespace usar::controller
