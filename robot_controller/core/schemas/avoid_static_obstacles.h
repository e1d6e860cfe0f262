#pragma once

#include <algorithm>
#include <cmath>

#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// avoid-static-obstacles (thesis eq. 4.4-4.7): the sum of one repulsive vector
/// per laser return closer than `influence`, each pointing from the return
/// towards the robot (orientation pi + bearing, eq. 4.4), summed in component
/// form (eq. 4.5-4.6).
///
/// Choice (eq. 4.4 gives the magnitude 1 - 1/d^2, which *grows* with distance
/// and is negative below 1 m, contradicting "a vector is calculated extending
/// from every obstacle towards the robot" and the schema's purpose): each
/// return's magnitude is 1 at or inside `safety_margin` and falls linearly to 0
/// at `influence`:
///
///   m(d) = 1                                        d <= safety_margin
///        = (influence - d) / (influence - safety_margin)   safety_margin < d < influence
///        = 0                                        d >= influence
///
/// Each return is weighted by the beam spacing relative to the thesis's 0.5 deg
/// SICK (ObstaclesSchema::beam_weight), so the schema's strength does not depend
/// on the beam count. Distances in metres (the thesis's "influence 1280" is in
/// millimetres, as Player reported laser ranges: 1.28 m).
class AvoidStaticObstacles final : public MotorSchema {
 public:
  AvoidStaticObstacles(double influence, double safety_margin, double exponent)
      : influence_(influence), margin_(safety_margin), exponent_(exponent) {}

  /// m(d) above, exposed for tests.
  static double falloff(double d, double influence, double margin, double exponent) {
    if (d >= influence) return 0.0;
    if (d <= margin) return 1.0;
    const double f = (influence - d) / std::max(1e-9, influence - margin);
    return exponent == 1.0 ? f : exponent == 2.0 ? f * f : std::pow(f, exponent);
  }

  ActionVector update(const SchemaContext& ctx) override {
    double x = 0.0, y = 0.0;
    for (const ObstacleReturn& r : ctx.obstacles.returns()) {
      if (r.range >= influence_) continue;
      const double m = falloff(r.range, influence_, margin_, exponent_);
      x -= m * r.cos_b;
      y -= m * r.sin_b;
    }
    const double w = ctx.obstacles.beam_weight();
    return ActionVector::components(x * w, y * w);
  }
  void set_param(const std::string& name, double value) override {
    if (name == "influence") influence_ = value;
    if (name == "safety_margin") margin_ = value;
    if (name == "exponent") exponent_ = value;
  }

 private:
  double influence_;
  double margin_;
  double exponent_;
};

}  // namespace usar::controller
