#include "common/core/robot_status.h"

namespace usar {

const char* control_mode_name(ControlMode m) {
  switch (m) {
    case ControlMode::kUnknown: return "unknown";
    case ControlMode::kAutonomous: return "autonomous";
    case ControlMode::kTeleoperated: return "teleoperated";
    case ControlMode::kWeighted: return "weighted";
    case ControlMode::kBehaviourSwitching: return "behaviour_switching";
    case ControlMode::kBehaviourWeighting: return "behaviour_weighting";
  }
  return "unknown";
}

}  // namespace usar
