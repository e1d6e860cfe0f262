#pragma once

#include <string>

#include "robot_controller/core/controller.h"

namespace usar::controller {

// A robot's OperatorState as a YAML document: the file a controller writes on every change so
// that the controller the launcher restarts takes it back (robot_controller/node/state_file.h).
// The behaviour set is written as behaviour_set_to_yaml() writes it (`active`, `behaviours`);
// beside it:
//
//   robot: robot_2
//   mode: weighted
//   autonomy_weight: 0.5
//   override: false
//   emergency_stop: false
//   waypoint_gain: 1
//   waypoints_xy: [1.5, 2, 4, 2.5]   # x0, y0, x1, y1, ... (m, world frame), the next one first

/// The document of `s` for robot `robot_id`.
std::string operator_state_to_yaml(const std::string& robot_id, const OperatorState& s);

struct ParsedOperatorState {
  bool ok = false;
  std::string error;  ///< every problem, one per line, when !ok
  std::string robot_id;
  OperatorState state;
};

/// Reads a document written by operator_state_to_yaml() strictly (unknown keys, types, ranges).
/// `source` names it in messages (the file's path). Never throws.
ParsedOperatorState parse_operator_state(const std::string& text, const std::string& source);

}  // namespace usar::controller
