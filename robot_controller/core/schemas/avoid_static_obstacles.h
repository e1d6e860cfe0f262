#pragma once

#include <cmath>

#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// avoid-static-obstacles (thesis eq. 4.4-4.7): the sum of one repulsive vector
/// per laser return closer than `influence`, each pointing from the return
/// towards the robot (orientation pi + bearing).
///
/// Choice: the thesis's magnitude 1 - 1/d^2 grows with distance (and is
/// negative below 1 m); we use the intent stated beside it, a magnitude that
/// falls with distance: 1 at or inside `safety_margin`, falling linearly to 0
/// at `influence`. Each return is weighted by the beam spacing relative to the
/// thesis's 0.5 deg, so the schema's strength does not depend on the beam count.
class AvoidStaticObstacles final : public MotorSchema {
 public:
  AvoidStaticObstacles(double influence, double safety_margin) : influence_(influence), margin_(safety_margin) {}

  ActionVector update(const SchemaContext& ctx) override {
    const LaserScan& scan = ctx.perception.laser;
    const double weight = scan.angle_increment > 0 ? scan.angle_increment / (0.5 * kPi / 180.0) : 1.0;
    double x = 0.0, y = 0.0;
    const double span = std::max(1e-6, influence_ - margin_);
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double d = scan.ranges[i];
      if (!(d < influence_)) continue;  // also skips +inf (no return) and NaN
      const double m = d <= margin_ ? 1.0 : (influence_ - d) / span;
      const double bearing = scan.bearing(i);
      x -= m * std::cos(bearing);
      y -= m * std::sin(bearing);
    }
    return ActionVector::components(x * weight, y * weight);
  }
  void set_param(const std::string& name, double value) override {
    if (name == "influence") influence_ = value;
    if (name == "safety_margin") margin_ = value;
  }

 private:
  double influence_;
  double margin_;
};

}  // namespace usar::controller
