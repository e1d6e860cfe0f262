#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/core/params.h"
#include "common/core/perception.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/perception/obstacles.h"

namespace usar::controller {

/// What a motor schema may look at in one cycle: the raw perception, the
/// perceptual schemas' output and the current point of interest.
struct SchemaContext {
  const Perception& perception;
  const ObstaclesSchema& obstacles;
  std::optional<Vec2> goal;  ///< world frame: object of interest, waypoint or frontier (goal selection)
};

/// A motor schema (thesis 4.5.2): each cycle it proposes an action vector; the
/// behaviour multiplies its magnitude by the schema's gain (eq. 3.2) and sums
/// (eq. 3.4). Each schema type lives in its own file in this folder; its
/// parameters and their ranges are described in schema_types.cpp.
class MotorSchema {
 public:
  virtual ~MotorSchema() = default;
  /// Called in the control loop. Returns the ungained vector; must not throw or allocate.
  virtual ActionVector update(const SchemaContext& ctx) = 0;
  /// Applies a parameter (already validated against the type's ParamSpec); unknown names are ignored.
  virtual void set_param(const std::string& name, double value) = 0;
};

/// Creates a schema of a registered type with its parameters; nullptr for an unknown type.
/// `seed` feeds schemas that use randomness (noise).
std::unique_ptr<MotorSchema> make_schema(const std::string& type, const ParamSet& params, std::uint64_t seed);

}  // namespace usar::controller
