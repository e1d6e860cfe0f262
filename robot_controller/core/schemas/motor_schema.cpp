#include "robot_controller/core/schemas/motor_schema.h"

#include "robot_controller/core/schemas/avoid_static_obstacles.h"
#include "robot_controller/core/schemas/move_ahead.h"
#include "robot_controller/core/schemas/move_to_goal.h"
#include "robot_controller/core/schemas/noise.h"

namespace usar::controller {

std::unique_ptr<MotorSchema> make_schema(const std::string& type, const ParamSet& p, std::uint64_t seed) {
  if (type == "move_ahead") return std::make_unique<MoveAhead>();
  if (type == "noise") return std::make_unique<Noise>(static_cast<int>(p.get_or("persistence", 100)), seed);
  if (type == "move_to_goal") return std::make_unique<MoveToGoal>(p.get_or("min_distance", 0.25));
  if (type == "avoid_static_obstacles")
    return std::make_unique<AvoidStaticObstacles>(p.get_or("influence", 1.28), p.get_or("safety_margin", 0.2));
  return nullptr;
}

}  // namespace usar::controller
