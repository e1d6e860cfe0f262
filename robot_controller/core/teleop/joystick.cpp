#include "robot_controller/core/teleop/joystick.h"

#include <cmath>

namespace usar::controller {

CommandResult Joystick::set(const JoystickInput& in, SimTime now) {
  if (in.released) {
    held_ = false;
    forward_ = left_ = 0.0;
    ever_ = true;
    updated_ = now;
    return CommandResult::ok();
  }
  if (!std::isfinite(in.forward) || !std::isfinite(in.left))
    return CommandResult::refused("joystick forward = " + format_number(in.forward) + ", left = " +
                                  format_number(in.left) + " is not a finite number");
  const double m = std::hypot(in.forward, in.left);
  if (m > 1.0 + 1e-9)
    return CommandResult::refused("joystick deflection |(" + format_number(in.forward) + ", " + format_number(in.left) +
                                  ")| = " + format_number(m) + " is out of range (allowed: 0 .. 1)");
  forward_ = in.forward;
  left_ = in.left;
  held_ = true;
  ever_ = true;
  updated_ = now;
  return CommandResult::ok();
}

bool Joystick::active(SimTime now) const {
  return held_ && (now - updated_).seconds() <= cfg_.joystick_timeout_s && (forward_ != 0.0 || left_ != 0.0);
}

bool Joystick::stale(SimTime now) const { return held_ && (now - updated_).seconds() > cfg_.joystick_timeout_s; }

ActionVector Joystick::vector(SimTime now) const {
  if (!active(now)) return {};
  return ActionVector::components(forward_, left_).scaled(cfg_.joystick_gain);
}

}  // namespace usar::controller
