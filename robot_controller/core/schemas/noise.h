#pragma once

#include "common/core/rng.h"
#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// noise (thesis eq. 4.2): magnitude 1 towards a pseudo-random heading that is
/// held for `persistence` cycles ("the robot will attempt to face the direction
/// for a constant number of time steps").
///
/// Choices: the thesis draws the orientation "from 0 to pi/2", which would only
/// ever pull the robot to one side; we draw the heading uniformly from the full
/// circle. It is held in the *world* frame and re-expressed in the robot frame
/// every cycle (a heading held in the robot frame would be a constant sideways
/// urge that just makes the robot circle), so for `persistence` cycles the
/// robot is drawn towards one compass direction, which is what lets it leave
/// a local minimum. Deterministic for a given seed.
class Noise final : public MotorSchema {
 public:
  Noise(int persistence, std::uint64_t seed) : persistence_(persistence), rng_(seed) {}

  ActionVector update(const SchemaContext& ctx) override {
    if (cycles_left_ <= 0) {
      heading_ = rng_.uniform(-kPi, kPi);
      cycles_left_ = persistence_;
    }
    --cycles_left_;
    return ActionVector::polar(1.0, wrap_angle(heading_ - ctx.perception.pose.theta));
  }
  void set_param(const std::string& name, double value) override {
    if (name == "persistence") {
      persistence_ = static_cast<int>(value);
      if (cycles_left_ > persistence_) cycles_left_ = persistence_;
    }
  }
  /// The world-frame heading currently held (rad).
  double heading() const { return heading_; }

 private:
  int persistence_;
  Rng rng_;
  double heading_ = 0.0;
  int cycles_left_ = 0;
};

}  // namespace usar::controller
