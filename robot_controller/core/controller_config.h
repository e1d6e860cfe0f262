#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/params.h"

namespace usar::controller {

// Configuration of a robot controller (plain structs with defaults; filled from
// the profile by robot_controller/config and validated there once). Every key
// is documented in docs/configuration.md; the reasons for the defaults are in
// docs/controller.md.

/// The mediator's five modes (thesis 3.4.2; robot_controller/core/mediator/modes/).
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

/// A behaviour: a named set of gained motor schemas (thesis 3.2, 4.6).
struct BehaviourConfig {
  std::string name;
  std::vector<SchemaConfig> schemas;
};

/// The command evaluator (thesis 4.7.5), applied to every source.
struct EvaluatorConfig {
  bool enabled = true;
  double horizon_s = 1.0;          ///< how far ahead the pose is predicted
  int samples = 4;                 ///< predicted poses checked along the horizon (the last one at horizon_s)
  double clearance_m = 0.35;       ///< a predicted robot centre closer than this to an obstacle is "too close"
  double obstacle_factor = 0.5;    ///< magnitude multiplier for a too-close command (0 < f <= 1)
  double away_factor = 0.5;        ///< multiplier for a command leading away from an unidentified object of interest
  double tolerance_m = 0.02;       ///< changes of distance smaller than this are not "closer" or "away"
};

struct MediatorConfig {
  Mode mode = Mode::kWeighted;
  double autonomy_weight = 0.5;    ///< [0, 1], the autonomy slider (weighted mode)
  bool override_on = false;        ///< operator commands unquestioned: the evaluator only reports
  /// Weighted mode with no operator input (joystick released or stale, no
  /// waypoint queued): true = the autonomy drives alone, false = the thesis's
  /// literal w * autonomy (an idle operator then slows the robot to w).
  bool idle_operator_full_autonomy = true;
  EvaluatorConfig evaluator;
};

struct TeleopConfig {
  double joystick_timeout_s = 0.5; ///< sim seconds; stale joystick input counts as released
  double joystick_gain = 30.0;     ///< magnitude of a full-deflection joystick vector
  double waypoint_gain = 30.0;     ///< magnitude of the waypoint manager's vector
  double waypoint_reached_m = 0.12;
  double waypoint_slow_radius_m = 0.5;  ///< the waypoint vector shrinks linearly inside this distance (0 = never)
  int max_waypoints = 100;
};

struct PerceptionConfig {
  double identify_range_m = 3.0;       ///< blob colours farther than this are never trusted
  double classify_range_m = 1.0;       ///< the robot tells real from negative within this range
  double duplicate_threshold_m = 0.3;  ///< candidates closer than this are one victim
  double registry_match_m = 0.4;       ///< a registry entry this close to a tracked victim is that victim
  double camera_fov_deg = 90.0;        ///< the robot's own camera (what it searches)
  double landmark_revisit_s = 2.0;     ///< a fiducial sensed again after this long unseen is a new visit
  int max_victims = 128;               ///< tracked victims (memory is fixed at start)
  int max_landmarks = 128;
};

/// The finite state machine that picks the active behaviour (thesis 3.2, 5.4).
struct FsmConfig {
  std::string approach_behaviour = "approach";
  double seen_within_s = 5.0;          ///< only objects of interest seen this recently start an approach
  double lost_after_s = 10.0;          ///< approach abandoned if the object is not seen for this long
  double approach_timeout_s = 20.0;    ///< approach abandoned without progress for this long
  double progress_m = 0.25;            ///< getting this much closer counts as progress
};

/// Goal selection for move-to-goal while exploring: frontiers of the robot's own searched map.
struct ExploreConfig {
  bool frontiers = true;               ///< false: explore without goals (the thesis's wandering)
  double search_cell_m = 0.25;         ///< searched-map resolution
  double search_range_m = 3.0;         ///< a cell counts as searched once inside the camera view this close
  double min_goal_distance_m = 1.0;    ///< frontiers closer than this are not chosen (and count as reached)
  double turn_cost_m_per_rad = 1.5;    ///< goal cost = distance + this * |bearing|
  double reselect_s = 2.0;             ///< the goal is re-chosen at least this often
  double progress_timeout_s = 15.0;    ///< a goal not approached by progress_m within this is blacklisted
  double progress_m = 0.5;
  double blacklist_radius_m = 0.75;
  int max_blacklist = 256;
};

struct MapConfig {
  double resolution_m = 0.02;  ///< thesis 5.4: 2 cm cells, a 1000 x 1000 map for 20 m
  int hit_increment = 2;
  int black_threshold = 20;
  /// Extent: 0 = the arena the simulation announces on rt/usar/world (plus margin_m).
  double width_m = 0.0;
  double height_m = 0.0;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double margin_m = 0.5;       ///< added around the announced arena (walls sit on its border)
  int publish_every_ticks = 5; ///< incremental MapUpdate_ period
  double snapshot_period_s = 10.0;  ///< full snapshot period (late joiners, gaps)
};

/// How the drive turns an action vector's magnitude into forward speed (drive.h).
enum class DriveSpeed {
  kCosine,     ///< ours: slows by the cosine of the heading error, turns in place for vectors behind
  kMagnitude,  ///< the thesis's literal reading (4.6): speed from the magnitude alone, the orientation only turns
};

/// Action vector -> (linear, angular) mapping for a differential drive (drive.h).
struct DriveConfig {
  DriveSpeed speed = DriveSpeed::kCosine;
  double max_linear = 0.5;             ///< m/s, at or below the body's limit
  double max_angular = 1.75;           ///< rad/s
  double full_speed_magnitude = 30.0;  ///< |vector| at which the robot drives at full speed
  double turn_hysteresis_deg = 45.0;   ///< a vector this close to straight behind keeps the last turn direction
};

/// Which stream carries a controller process's victim candidates (controller.publish.candidates).
enum class CandidatesStream {
  kPerRobot,  ///< rt/usar/victim_candidates, one sample per robot and candidates tick
  kBatch,     ///< rt/usar/victim_candidates/batch, one sample per process per tick with its robots' lists
  kBoth,      ///< both: the services read the batch, external tools keep the per-robot topic
};

struct PublishConfig {
  int status_every_ticks = 1;
  /// At most lockstep::kRegistryDelayTicks: the bridge decides the registry of a tick once every
  /// robot's candidates have reached it, and the controllers wait for that decision.
  int candidates_every_ticks = 1;
  /// Lockstep start: a controller answers its first tick only once the bridge is there (its
  /// registry progress writer, created after its candidates reader, has matched), so the
  /// registry is built from every candidate from the first tick on, in every run; waited for at
  /// most kLockstepStartWaitS. Off: no wait (a system without a bridge).
  bool lockstep_wait_for_bridge = false;
  /// Also publish a robot's status at every tick it stops (a stop reason), not only every
  /// status_every_ticks. Off (the trials): a reader in lockstep (the simulated operator, the
  /// intervention service) then knows which ticks carry a status.
  bool status_on_stop = true;
  /// The per-robot topic, the batch, or both; in real time and lockstep alike.
  CandidatesStream candidates = CandidatesStream::kPerRobot;
};

/// Whether the controllers write the candidates' batch topic, which the intervention service,
/// the bridge and the fleet bench then read instead of the per-robot topic.
inline bool candidates_batched(const PublishConfig& p) { return p.candidates != CandidatesStream::kPerRobot; }
/// Whether the controllers write the per-robot candidates topic.
inline bool candidates_per_robot(const PublishConfig& p) { return p.candidates != CandidatesStream::kBatch; }

/// Lockstep start: the longest a controller holds tick 0 back for the bridge (then it runs on,
/// with a warning that the run is not reproducible).
inline constexpr double kLockstepStartWaitS = 10.0;

struct ControllerConfig {
  std::string active_behaviour = "explore";
  /// Behaviours from the profile; they replace or add to the built-in ones
  /// (explore, approach) by name.
  std::vector<BehaviourConfig> behaviours;
  MediatorConfig mediator;
  TeleopConfig teleop;
  PerceptionConfig perception;
  FsmConfig fsm;
  ExploreConfig explore;
  MapConfig map;
  DriveConfig drive;
  PublishConfig publish;
  double sensor_timeout_s = 0.3;       ///< sim seconds without a sensor frame before a safe stop
  std::uint64_t seed = 1;              ///< noise schema seed (mixed with the robot id)
  int robots_per_process = 1;          ///< the launcher groups robots into controller processes
  /// Folder of the operator-state files, one per robot (<robot>.yaml), written on every change;
  /// relative to the working directory; "" = none (a restarted controller then starts afresh).
  std::string state_dir = "run/controllers";
  /// Start from the robot's state file (the launcher sets it when it restarts a controller).
  bool restore_state = false;
};

/// Mode names as written in profiles and logs ("autonomous", ...).
const char* mode_name(Mode m);

}  // namespace usar::controller
