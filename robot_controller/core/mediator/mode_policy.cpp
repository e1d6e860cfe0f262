#include "robot_controller/core/mediator/mode_policy.h"

#include "robot_controller/core/mediator/modes/autonomous.h"
#include "robot_controller/core/mediator/modes/behaviour_switching.h"
#include "robot_controller/core/mediator/modes/behaviour_weighting.h"
#include "robot_controller/core/mediator/modes/teleoperated.h"
#include "robot_controller/core/mediator/modes/weighted.h"

namespace usar::controller {

const ModePolicy& mode_policy(Mode m) {
  switch (m) {
    case Mode::kAutonomous: return modes::kAutonomous;
    case Mode::kTeleoperated: return modes::kTeleoperated;
    case Mode::kWeighted: return modes::kWeighted;
    case Mode::kBehaviourSwitching: return modes::kBehaviourSwitching;
    case Mode::kBehaviourWeighting: return modes::kBehaviourWeighting;
  }
  return modes::kAutonomous;
}

const char* mode_name(Mode m) { return mode_policy(m).name; }

}  // namespace usar::controller
