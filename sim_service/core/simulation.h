#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/core/perception.h"
#include "common/core/rng.h"
#include "common/core/sim_time.h"
#include "sim_service/core/odometry.h"
#include "sim_service/core/physics.h"
#include "sim_service/core/sensors.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

enum class CommandVerdict { kAccepted, kClamped, kRefused };

struct CommandResult {
  CommandVerdict verdict = CommandVerdict::kAccepted;
  std::string reason;  ///< why it was clamped or refused
};

/// The sim's view of one robot's actuators.
struct ActuatorState {
  Velocity commanded;        ///< last accepted (possibly clamped) command
  Velocity applied;          ///< after acceleration limits and safe stop
  bool has_command = false;  ///< a command arrived at least once
  bool safe_stopped = false;
  std::string stop_reason;   ///< why the robot is held still (empty while it follows commands)
  Tick last_command_tick = 0;
  SimTime last_command_time;  ///< sim time the last accepted command arrived
  std::uint32_t refused = 0;
  std::uint32_t clamped = 0;
  std::string last_refusal;
  std::string last_clamp;
  std::uint32_t deadline_misses = 0;  ///< DDS command deadlines missed (real time; reported, not acted on)
};

/// Ground truth of one robot (metrics and trials only).
struct TruthState {
  Pose2D pose;
  double speed = 0.0;
  bool in_contact = false;
  bool wedged = false;  ///< commanded to move, touching something, not moving
  bool safe_stopped = false;
  double commanded_linear = 0.0;  ///< the accepted forward command in force during the last step
};

/// The USAR world in time: physics, sensors, command validation and safe stops.
/// One call to step() is one perception cycle (tick). Deterministic: the same
/// world, config and command sequence give the same trajectories.
///
/// Commands are judged in sim time only: a robot whose last accepted command is
/// command_timeout_s old at the start of a tick is stopped (safe stop) until a
/// new one arrives. Wall-clock lapses (DDS deadlines) are reported through
/// note_deadline_missed() but never stop a robot on their own.
class Simulation {
 public:
  Simulation(World world, const SimConfig& cfg, bool camera_occluded_by_obstacles);
  ~Simulation();

  std::size_t robot_count() const;
  const std::string& robot_id(std::size_t i) const;
  /// Index of a robot id, or -1.
  int index_of(const std::string& id) const;
  const World& world() const { return world_; }
  const SimConfig& config() const { return cfg_; }

  Tick tick() const { return tick_; }
  SimTime now() const;

  /// Submits a velocity command for robot `i` answering sensor tick `answered`.
  /// NaN or infinite values are refused (the previous command stays in force
  /// until the timeout); values beyond the body's limits are clamped. Both are
  /// counted in the actuator state with a readable reason. Never throws.
  CommandResult command(std::size_t i, Velocity v, Tick answered);

  /// Records that robot `i`'s command stream missed its DDS deadline (wall time).
  void note_deadline_missed(std::size_t i);

  /// Advances one tick: safe stops for lapsed commands, acceleration limits, physics.
  void step();

  /// Fills robot i's perception for the current tick.
  void perceive(std::size_t i, Perception& out);

  const ActuatorState& actuator(std::size_t i) const { return actuators_[i]; }
  TruthState truth(std::size_t i) const;
  /// Every robot's true pose (after the last step).
  const std::vector<Pose2D>& true_poses() const { return poses_; }

 private:
  World world_;
  SimConfig cfg_;
  Physics physics_;
  Sensors sensors_;
  Tick tick_ = 0;
  std::vector<ActuatorState> actuators_;
  std::vector<Rng> noise_;
  std::vector<Odometry> odometry_;
  std::vector<Pose2D> poses_, previous_poses_;
};

}  // namespace usar::sim
