#pragma once

#include <algorithm>

#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// move-to-goal (thesis eq. 4.3): towards the current point of interest, with
/// orientation = direction of the point - the robot's heading (eq. 4.3's
/// Theta-dot - Theta-hat, wrapped to (-pi, pi]) and magnitude 1/d, d the
/// distance in metres, bounded below by `min_distance` so the vector stays
/// finite at the goal. Zero when there is no point of interest. The point is
/// chosen by goal selection (goal_selection.h): an object of interest being
/// approached, the operator's next waypoint, or a frontier of the robot's own
/// searched map.
class MoveToGoal final : public MotorSchema {
 public:
  explicit MoveToGoal(double min_distance) : min_distance_(min_distance) {}

  ActionVector update(const SchemaContext& ctx) override {
    if (!ctx.goal) return {};
    const Pose2D& pose = ctx.perception.pose;
    const double d = std::max(min_distance_, pose.distance_to(*ctx.goal));
    return ActionVector::polar(1.0 / d, pose.bearing_to(*ctx.goal));
  }
  void set_param(const std::string& name, double value) override {
    if (name == "min_distance") min_distance_ = value;
  }

 private:
  double min_distance_;
};

}  // namespace usar::controller
