#include "robot_controller/core/schemas/motor_schema.h"

#include "robot_controller/core/schema_types.h"

#include "robot_controller/core/schemas/avoid_static_obstacles.h"
#include "robot_controller/core/schemas/move_ahead.h"
#include "robot_controller/core/schemas/move_to_goal.h"
#include "robot_controller/core/schemas/noise.h"

namespace usar::controller {

namespace {

// A parameter's value, or its type's default when the set does not name it.
double param(const ParamSet& p, const std::string& type, const std::string& name) {
  if (auto v = p.get(name)) return *v;
  const SchemaTypeInfo* info = find_schema_type(type);
  const ParamSpec* spec = info != nullptr ? find_spec(info->params, name) : nullptr;
  return spec != nullptr ? spec->default_value : 0.0;
}

}  // namespace

std::unique_ptr<MotorSchema> make_schema(const std::string& type, const ParamSet& p, std::uint64_t seed) {
  if (type == "move_ahead") return std::make_unique<MoveAhead>();
  if (type == "noise") return std::make_unique<Noise>(static_cast<int>(param(p, type, "persistence")), seed);
  if (type == "move_to_goal") return std::make_unique<MoveToGoal>(param(p, type, "min_distance"));
  if (type == "avoid_static_obstacles")
    return std::make_unique<AvoidStaticObstacles>(param(p, type, "influence"), param(p, type, "safety_margin"),
                                                  param(p, type, "exponent"));
  return nullptr;
}

}  // namespace usar::controller
