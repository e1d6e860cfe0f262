#pragma once

#include "common/core/sim_time.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/commands.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// The operator's joystick (thesis 4.7.1) as an exterior control with a gain.
///
/// The stick position (forward, left), |.| <= 1, becomes the action vector
/// gain * (forward, left) in component form (eq. 3.3): its magnitude is the
/// thesis's speed = sqrt(x^2 + y^2) (eq. 4.8) times the gain, its orientation
/// atan2(left, forward), the angle from straight ahead (eq. 4.9 writes
/// arctan(Click_x / Click_y) with y pointing forward: the same angle, with the
/// quadrant kept). A stick pulled back (forward < 0) means *drive backward*
/// (thesis: "points below the horizontal cross-hair line produce backward
/// movement"), which the vector alone cannot say: reverse() tells the mediator.
///
/// Released, or no update within teleop.joystick_timeout_s of sim time, is
/// zero, never the last value.
class Joystick {
 public:
  explicit Joystick(const TeleopConfig& cfg) : cfg_(cfg) {}

  /// Validates and stores a stick position received at sim time `now`.
  /// Refuses non-finite values and |(forward, left)| > 1 with a reason.
  CommandResult set(const JoystickInput& in, SimTime now);
  /// The stick's vector at `now` (zero when released or stale).
  ActionVector vector(SimTime now) const;
  /// Held (not released) and fresh at `now`.
  bool active(SimTime now) const;
  /// Active and pulled back: the operator wants to drive backward.
  bool reverse(SimTime now) const { return active(now) && forward_ < 0.0; }
  /// Fresh input that is not released but was too old: the reason it reads zero.
  bool stale(SimTime now) const;
  void set_gain(double g) { cfg_.joystick_gain = g; }

 private:
  TeleopConfig cfg_;
  double forward_ = 0.0;
  double left_ = 0.0;
  bool held_ = false;
  bool ever_ = false;
  SimTime updated_;
};

}  // namespace usar::controller
