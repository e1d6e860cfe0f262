#pragma once

#include <vector>

#include "common/core/perception.h"
#include "robot_controller/core/drive.h"
#include "robot_controller/core/mediator/command_evaluator.h"
#include "robot_controller/core/mediator/mode_policy.h"

namespace usar::controller {

/// The sources and the operator's settings for one cycle.
struct MediatorInputs {
  Mode mode = Mode::kWeighted;
  double autonomy_weight = 0.5;
  bool override_on = false;
  bool emergency_stop = false;
  ActionVector autonomy;         ///< the active behaviour's vector
  ActionVector joystick;         ///< zero when released or stale
  bool joystick_active = false;
  bool joystick_reverse = false; ///< the stick is pulled back: drive backward
  ActionVector waypoint;         ///< zero when the queue is empty
  bool waypoint_active = false;
};

/// What the mediator decided.
struct MediatorOutput {
  ActionVector autonomy;   ///< after evaluation
  ActionVector joystick;   ///< after evaluation
  ActionVector waypoint;   ///< after evaluation
  ActionVector blended;    ///< what drives the robot
  bool reverse = false;    ///< blended is executed backwards (drive.h)
  Velocity command;
  std::vector<EvaluatorNote> notes;
};

/// The mediator (thesis 3.4.2, 4.7.5). Each cycle: evaluate every source the
/// mode executes (the autonomous one included) with the command evaluator;
/// blend them as the mode says (modes/); map the result to (linear, angular)
/// (drive.h). Override (operator commands unquestioned) makes the evaluator
/// only report for the joystick and waypoint sources; the autonomy is always
/// evaluated. An emergency stop wins over every mode and override: the command
/// is exactly zero. A non-finite result never reaches the actuators (zero).
class Mediator {
 public:
  static constexpr std::size_t kMaxNotes = 8;
  Mediator(const MediatorConfig& cfg, const DriveConfig& drive);

  /// Called in the control loop once per cycle; never allocates.
  const MediatorOutput& step(const MediatorInputs& in, const EvaluationScene& scene);

  const CommandEvaluator& evaluator() const { return evaluator_; }

 private:
  MediatorConfig cfg_;
  DriveConfig drive_;
  CommandEvaluator evaluator_;
  DriveMapper drive_mapper_;
  MediatorOutput out_;
};

}  // namespace usar::controller
