#pragma once

#include "common/core/rng.h"
#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// noise (thesis eq. 4.2): magnitude 1 towards a random heading that is held
/// for `persistence` cycles.
///
/// Choices: the heading is drawn uniformly from the full circle and held in the
/// *world* frame (held in the robot frame, a constant sideways urge would just
/// make the robot circle); the thesis's "0 to pi/2" range would only ever turn
/// it one way. The vector is re-expressed in the robot frame each cycle.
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
    if (name == "persistence") persistence_ = static_cast<int>(value);
  }

 private:
  int persistence_;
  Rng rng_;
  double heading_ = 0.0;
  int cycles_left_ = 0;
};

}  // namespace usar::controller
