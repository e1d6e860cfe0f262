#pragma once

#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// What the mediator blends in one cycle: the autonomy's vector and the
/// operator's (joystick + waypoint manager), each already evaluated.
struct BlendInputs {
  ActionVector autonomy;
  ActionVector operator_vector;
  bool operator_active = false;  ///< joystick held and fresh, or a waypoint queued
  double autonomy_weight = 0.5;  ///< the autonomy slider, [0, 1]
  bool idle_operator_full_autonomy = true;
};

/// How one mediator mode behaves (thesis 3.4.2, 4.7.5). One file per mode in modes/.
struct ModePolicy {
  Mode mode;
  const char* name;
  bool runs_fsm;                 ///< the FSM picks the behaviour (false: the operator's active behaviour runs)
  bool executes_autonomy;        ///< the autonomous vector can move the robot
  bool executes_operator;        ///< joystick and waypoint vectors can move the robot
  bool waypoints_guide_autonomy; ///< queued waypoints are move-to-goal's goal
  bool accepts_behaviour_edits;  ///< switch / add / remove / set gains at run time
  ActionVector (*blend)(const BlendInputs&);
};

/// The policy of mode `m`.
const ModePolicy& mode_policy(Mode m);

}  // namespace usar::controller
