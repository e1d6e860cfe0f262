#pragma once

#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// move-ahead (thesis eq. 4.1): magnitude 1, orientation 0 (straight ahead).
/// It has no parameters; its gain is its whole effect.
class MoveAhead final : public MotorSchema {
 public:
  ActionVector update(const SchemaContext&) override { return ActionVector::polar(1.0, 0.0); }
  void set_param(const std::string&, double) override {}
};

}  // namespace usar::controller
