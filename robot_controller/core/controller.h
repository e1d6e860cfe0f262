#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/perception.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/behaviour.h"
#include "robot_controller/core/commands.h"
#include "robot_controller/core/controller_config.h"
#include "robot_controller/core/explore/frontier_explorer.h"
#include "robot_controller/core/explore/search_map.h"
#include "robot_controller/core/fsm.h"
#include "robot_controller/core/goal_selection.h"
#include "robot_controller/core/mediator/mediator.h"
#include "robot_controller/core/perception/landmarks.h"
#include "robot_controller/core/perception/obstacles.h"
#include "robot_controller/core/perception/victims.h"
#include "robot_controller/core/teleop/joystick.h"
#include "robot_controller/core/teleop/waypoint_manager.h"

namespace usar::controller {

/// Everything one control tick decided, for the actuators and the robot's status.
struct TickOutput {
  Tick tick = 0;
  SimTime stamp;
  Pose2D pose;
  Velocity command;              ///< what goes to the actuators
  ActionVector autonomy;         ///< the active behaviour's vector, after evaluation (when executed)
  ActionVector joystick;         ///< after evaluation (when executed)
  ActionVector waypoint;         ///< after evaluation (when executed)
  ActionVector blended;          ///< what the mediator chose
  bool reverse = false;          ///< blended executed backwards (joystick pulled back)
  std::vector<SchemaOutput> schemas;  ///< kMaxSchemasPerBehaviour entries; the first schema_count are this tick's
  int schema_count = 0;
  std::vector<EvaluatorNote> notes;
  Goal goal;                     ///< move-to-goal's point of interest this tick
  FsmState fsm_state = FsmState::kExplore;
  bool fsm_suspended = false;    ///< behaviour_switching: the operator's behaviour runs
  std::string behaviour;         ///< the behaviour that ran
  std::string stop_reason;       ///< empty while driving normally
  int invalid_beams = 0;
};

/// What the operator set on one robot, which outlives a restart of its controller process:
/// the mediator's mode, autonomy weight and override, the emergency stop, the waypoint
/// queue and its gain, and the behaviour set (robot_controller/node/state_file.h keeps it in a file).
struct OperatorState {
  Mode mode = Mode::kAutonomous;
  double autonomy_weight = 0.0;
  bool override_on = false;
  bool emergency_stopped = false;
  double waypoint_gain = 0.0;
  std::vector<Vec2> waypoints;  ///< world frame, in queue order (the next one first)
  std::string active_behaviour;
  std::vector<BehaviourConfig> behaviours;
};

/// One robot's controller: perceptual schemas, behaviours and the FSM (the
/// autonomy), the joystick, the waypoint manager and behaviour editing (the
/// three levels of teleoperation), the mediator with its command evaluator,
/// and the robot's occupancy-grid map. No middleware: the DDS node converts
/// messages to these types and calls tick() once per sensor frame and the
/// command functions between ticks, on one thread, so every tick sees one
/// consistent snapshot of the operator's inputs and parameters.
class RobotController {
 public:
  /// Throws std::invalid_argument if the configuration's behaviours are invalid.
  /// The map exists from the start if cfg.map gives an extent; otherwise once set_arena() is called.
  RobotController(std::string robot_id, const ControllerConfig& cfg);

  /// The arena the simulation announced (rt/usar/world): [0, width] x [0, height] m.
  /// Creates the map (allocates) unless cfg.map gives an explicit extent or the
  /// same arena was set before. Not for the control loop.
  void set_arena(double width_m, double height_m);

  /// One control cycle. Called in the control loop once per sensor frame.
  /// Never throws; does not allocate in steady state (except a map tile the
  /// first time a laser return falls in it). Invalid perception gives
  /// a stop with a reason; an emergency stop gives zero.
  const TickOutput& tick(const Perception& p);

  // Operator commands (between ticks). `now` is the robot's current sim time.
  // Exactly one result each; refused commands change nothing.
  CommandResult joystick(const JoystickInput& in, SimTime now);
  CommandResult waypoints(const WaypointInput& in, SimTime now);
  CommandResult behaviour(const BehaviourInput& in, SimTime now);
  CommandResult mode(const ModeInput& in, SimTime now);
  CommandResult emergency_stop(bool engage, const std::string& operator_id, const std::string& command_id, SimTime now);
  /// What the operator set (mode, weight, override, e-stop, waypoints, behaviours). Allocates.
  OperatorState operator_state() const;
  /// Counts the changes of operator_state(): every accepted mode, waypoint, behaviour and
  /// emergency-stop command, and every waypoint reached. Cheap; for the control loop.
  std::uint64_t operator_revision() const { return operator_revision_; }
  /// A restarted controller takes back what the operator had set (operator_state() of the
  /// controller that died). Refuses, changing nothing, a state this configuration cannot hold
  /// (unknown mode, invalid behaviours, waypoints outside the arena or too many). Not for the control loop.
  CommandResult restore(const OperatorState& s, SimTime now);
  /// A victim registry entry (the fleet's shared labels).
  void registry(const RegistryEntry& e) { victims_.apply_registry(e); }

  const std::string& robot_id() const { return robot_id_; }
  const ControllerConfig& config() const { return cfg_; }
  Mode current_mode() const { return mode_; }
  double autonomy_weight() const { return weight_; }
  bool override_on() const { return override_; }
  bool emergency_stopped() const { return estop_; }
  const BehaviourSet& behaviours() const { return *behaviours_; }
  std::vector<BehaviourConfig> behaviour_configs() const { return behaviours_->configs(); }
  const WaypointManager& waypoint_queue() const { return waypoints_; }
  const VictimsSchema& victims() const { return victims_; }
  const LandmarksSchema& landmarks() const { return landmarks_; }
  const ObstaclesSchema& obstacles() const { return obstacles_; }
  const BehaviourFsm& fsm() const { return fsm_; }
  /// The robot's occupancy grid (null until the extent is known).
  OccupancyGrid* map() { return map_.get(); }
  const OccupancyGrid* map() const { return map_.get(); }
  const SearchMap* search_map() const { return search_.get(); }
  /// Bytes this robot's maps hold (occupancy grid and search map: tiles allocated where the
  /// robot has seen something, and their tables); they grow with what it has seen, up to the arena.
  std::size_t map_bytes() const {
    return (map_ ? map_->cell_bytes() : 0) + (search_ ? search_->bytes() : 0);
  }
  const FrontierExplorer& explorer() const { return explorer_; }
  /// Sim seconds since the last accepted operator command; negative if none yet.
  double operator_input_age(SimTime now) const {
    return has_operator_input_ ? (now - last_operator_input_).seconds() : -1.0;
  }
  const TickOutput& last() const { return out_; }

 private:
  void create_maps(const GridGeometry& g);
  void stop(const char* why);
  void touch(SimTime now) {
    has_operator_input_ = true;
    last_operator_input_ = now;
  }
  std::optional<std::pair<Vec2, Vec2>> arena_bounds() const;

  std::string robot_id_;
  ControllerConfig cfg_;
  std::unique_ptr<BehaviourSet> behaviours_;
  Behaviour* running_ = nullptr;
  ObstaclesSchema obstacles_;
  VictimsSchema victims_;
  LandmarksSchema landmarks_;
  BehaviourFsm fsm_;
  Joystick joystick_;
  WaypointManager waypoints_;
  Mediator mediator_;
  FrontierExplorer explorer_;
  std::unique_ptr<OccupancyGrid> map_;
  std::unique_ptr<SearchMap> search_;
  std::vector<ObstacleReturn> near_;  ///< returns within the evaluator's reach this cycle
  Pose2D marked_pose_;                ///< where the searched map was last marked
  bool marked_ = false;
  bool explicit_extent_ = false;
  double arena_w_ = 0.0, arena_h_ = 0.0;

  Mode mode_;
  double weight_;
  bool override_;
  bool estop_ = false;
  std::string estop_reason_;
  bool has_operator_input_ = false;
  SimTime last_operator_input_;
  std::uint64_t operator_revision_ = 0;
  TickOutput out_;
};

}  // namespace usar::controller
