#pragma once

#include <memory>
#include <optional>
#include <string>

#include "common/core/params.h"
#include "common/core/perception.h"
#include "robot_controller/core/action_vector.h"

namespace usar::controller {

/// What a motor schema may look at in one cycle.
struct SchemaContext {
  const Perception& perception;
  std::optional<Vec2> goal;  ///< current point of interest (world frame), if any
};

/// A motor schema (thesis 4.5.2): each cycle it proposes an action vector; the
/// behaviour multiplies it by the schema's gain and sums.
class MotorSchema {
 public:
  virtual ~MotorSchema() = default;
  /// Called in the control loop. Returns the ungained vector; must not throw or allocate.
  virtual ActionVector update(const SchemaContext& ctx) = 0;
  /// Applies a parameter (already validated against the type's ParamSpec).
  virtual void set_param(const std::string& name, double value) = 0;
};

/// Creates a schema of a registered type with its parameters; nullptr for an unknown type.
/// `seed` feeds schemas that use randomness (noise).
std::unique_ptr<MotorSchema> make_schema(const std::string& type, const ParamSet& params, std::uint64_t seed);

}  // namespace usar::controller
