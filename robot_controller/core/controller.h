#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/core/perception.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/controller_config.h"
#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// One schema's contribution in the last tick.
struct SchemaOutput {
  std::string name;
  std::string type;
  double gain = 0.0;
  ActionVector vector;  ///< gained
};

/// Everything one control tick decided, for the actuators and the robot's status.
struct TickOutput {
  Velocity command;
  ActionVector autonomy;            ///< active behaviour's vector
  ActionVector blended;             ///< what drove the robot
  std::vector<SchemaOutput> schemas;
  std::string stop_reason;          ///< empty while driving normally
};

/// One robot's controller core: perception in, velocity command out, once per
/// tick. No middleware; the DDS node converts messages to these types.
class RobotController {
 public:
  /// Throws std::invalid_argument if the configuration names an unknown behaviour or schema.
  RobotController(std::string robot_id, const ControllerConfig& cfg);

  /// Called in the control loop once per sensor tick. Never throws; does not
  /// allocate in steady state. Non-finite perception gives a stop with a reason.
  const TickOutput& tick(const Perception& p);

  const std::string& robot_id() const { return robot_id_; }
  const std::string& active_behaviour() const { return active_; }

 private:
  struct Slot {
    SchemaConfig config;
    std::unique_ptr<MotorSchema> schema;
  };
  std::string robot_id_;
  ControllerConfig cfg_;
  std::string active_;
  std::vector<Slot> slots_;
  TickOutput out_;
};

}  // namespace usar::controller
