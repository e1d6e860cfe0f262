#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/params.h"

namespace usar::controller {

// Configuration of a robot controller (plain structs with defaults; filled from
// the profile by robot_controller/config and validated there once).

/// The mediator's five modes (thesis 3.4.2).
enum class Mode {
  kAutonomous,
  kTeleoperated,
  kWeighted,
  kBehaviourSwitching,
  kBehaviourWeighting,
};

/// One motor schema inside a behaviour: an instance name, its type, gain and parameters.
struct SchemaConfig {
  std::string name;
  std::string type;
  double gain = 1.0;
  ParamSet params;
};

struct BehaviourConfig {
  std::string name;
  std::vector<SchemaConfig> schemas;
};

struct EvaluatorConfig {
  bool enabled = true;
  double horizon_s = 1.0;          ///< how far ahead the pose is predicted
  double clearance_m = 0.35;       ///< predicted distance to a laser return below this is "too close"
  double obstacle_factor = 0.5;    ///< magnitude multiplier for a too-close command (0 < f <= 1)
  double away_factor = 0.5;        ///< multiplier for a command leading away from an unidentified object of interest
};

struct MediatorConfig {
  Mode mode = Mode::kWeighted;
  double autonomy_weight = 0.5;    ///< [0, 1], the autonomy slider
  bool override_on = false;
  EvaluatorConfig evaluator;
};

struct TeleopConfig {
  double joystick_timeout_s = 0.5; ///< stale joystick input counts as released
  double joystick_gain = 30.0;     ///< magnitude of a full-deflection joystick vector
  double waypoint_gain = 80.0;
  double waypoint_reached_m = 0.12;
  int max_waypoints = 100;
};

struct PerceptionConfig {
  double identify_range_m = 3.0;       ///< beyond: object of interest (ambiguous)
  double classify_range_m = 1.0;       ///< the robot tells real from negative within this range
  double duplicate_threshold_m = 0.3;  ///< candidates closer than this are one victim
};

struct MapConfig {
  double resolution_m = 0.02;  ///< thesis: 2 cm cells (a 1000 x 1000 map for 20 m)
  int hit_increment = 2;
  int black_threshold = 20;
};

/// Action vector -> (linear, angular) mapping for a differential drive.
struct DriveConfig {
  double max_linear = 0.5;             ///< m/s, at or below the body's limit
  double max_angular = 1.75;           ///< rad/s
  double full_speed_magnitude = 30.0;  ///< |vector| at which the robot drives at full speed
};

struct ControllerConfig {
  std::string active_behaviour = "explore";
  std::vector<BehaviourConfig> behaviours;  ///< empty = the built-in thesis explore behaviour
  MediatorConfig mediator;
  TeleopConfig teleop;
  PerceptionConfig perception;
  MapConfig map;
  DriveConfig drive;
  double sensor_timeout_s = 0.3;       ///< sim seconds without a sensor frame before a safe stop
  std::uint64_t seed = 1;              ///< noise schema seed (mixed with the robot id)
  int robots_per_process = 1;          ///< the launcher groups robots into controller processes
};

}  // namespace usar::controller
