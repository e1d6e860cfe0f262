#pragma once

#include <cstdint>
#include <string>

namespace usar::sim {

// Configuration of the simulation service (plain structs with defaults; the
// profile loader in sim_service/config fills them from YAML and validates them).

enum class ClockMode {
  kRealTime,  ///< paced to the wall clock times `speed`
  kLockstep   ///< as fast as possible; tick k+1 waits for every robot's command for tick k
};

struct ClockConfig {
  ClockMode mode = ClockMode::kRealTime;
  double speed = 1.0;               ///< real-time speed factor
  double tick_s = 0.1;              ///< perception cycle (thesis: 100 ms)
  /// Lockstep: wall seconds a tick waits for the commands of robots whose controller is gone
  /// (its writer unmatched, or the launcher saw it die) before it starts without them (counted).
  /// A live controller is waited for, however slow (common/lockstep/peer_wait.h).
  double lockstep_timeout_s = 2.0;
  /// Lockstep: wall seconds a tick waits for a live peer (controller, operator) before the run
  /// fails as wedged (the sim stops with that error); longer than lockstep_timeout_s.
  double lockstep_wedged_s = 120.0;
  /// Lockstep start: also wait until this many readers of the ground truth are matched (a
  /// trial's recorder must see every tick from the first).
  int lockstep_truth_readers = 0;
  /// Lockstep: operators (the trials' simulated operator) the sim also waits for, at every
  /// `lockstep_operator_every_ticks`-th tick (their decision ticks): tick k+1 starts once each
  /// reported tick k ready on rt/usar/lockstep/ready, or after `lockstep_timeout_s` (counted).
  int lockstep_operators = 0;
  int lockstep_operator_every_ticks = 5;
  /// Lockstep debugging: a folder where each lockstep participant that supports it (the trials'
  /// simulated operator and runner) writes a per-tick digest of what it decided from
  /// (`<dir>/<process>.digest`), for usar_lockstep_diff to find where two runs first differ.
  /// "" (the default): off, nothing is digested.
  std::string lockstep_digest_dir;
  int physics_substeps = 10;        ///< Bullet steps per tick (docs/simulation.md: why 10)
  double max_duration_s = 0.0;      ///< stop after this much sim time; 0 = run until stopped
};

/// Pioneer-like differential-drive body.
struct RobotBodyConfig {
  double size_m = 0.4;                ///< side of the square body
  double max_linear = 0.5;            ///< m/s
  double max_angular = 1.75;          ///< rad/s (~100 deg/s)
  double max_linear_accel = 1.0;      ///< m/s^2
  double max_angular_accel = 4.0;     ///< rad/s^2
  double mass_kg = 9.0;
};

struct LaserConfig {
  double fov_deg = 180.0;
  int beams = 361;
  double range_m = 8.0;
  double range_min_m = 0.0;
  double noise_sd_m = 0.0;  ///< Gaussian range noise; 0 = exact
};

struct CameraConfig {
  double fov_deg = 90.0;          ///< wide-angle lens
  double range_m = 8.0;           ///< blobs farther than this are not reported
  double identify_range_m = 3.0;  ///< true colours only within this range (operator identification range)
};

struct FiducialConfig {
  double range_m = 2.0;
  double fov_deg = 180.0;
};

struct OdometryConfig {
  bool drift = false;                 ///< perfect localisation (thesis) unless on
  double linear_noise_per_m = 0.02;   ///< sd of position error added per metre travelled
  double angular_noise_per_rad = 0.02;
};

/// Which ray caster computes laser scans and lines of sight (sim_service/core/ray_caster.h).
enum class RayBackend {
  kGrid,   ///< GridRays: the fast static-geometry grid (default)
  kBullet  ///< BulletRays: Bullet's rayTest against exact box meshes (reference and baseline)
};

/// What a robot does when its commanded motion meets an obstacle, a wall or another robot
/// (sim_service/core/physics.h, docs/simulation.md "Contact").
enum class ContactModel {
  kBullet,  ///< Bullet's contact solver: robots are pushed back and slide along what they touch (default)
  kStall    ///< Player/Stage: a move that would overlap anything is not made and the robot stalls
};

/// Which stream carries the robots' actuator states (sim.publish.robot_states).
enum class RobotStatesStream {
  kPerRobot,  ///< rt/usar/sim_robot_state, one sample per robot (default)
  kBatch,     ///< rt/usar/sim_robot_states, one sample per tick with every state due at it
  kBoth       ///< both: the service readers take the batch, external tools keep the per-robot topic
};

/// How often the sim publishes what no reader needs at every tick (sim_service/core/publish_rate.h).
/// A lockstep trial runs so fast that every delivered sample counts: the trials set both to 5.
struct PublishConfig {
  /// rt/usar/clock, also whenever the lockstep timeout count changes. At most 10: the bridge
  /// paces its console cadences by this clock and catches up 1 s at a time.
  int clock_every_ticks = 1;
  /// rt/usar/sim_robot_state per robot, also whenever its safe stop, stop reason or command
  /// counters change. At most 10: the intervention's safe_stop rule ignores states 20 ticks old.
  int state_every_ticks = 1;
  /// Also publish a robot's state at once when its safe stop, stop reason or command counters
  /// change. Off (the trials): only every state_every_ticks, so a reader in lockstep (the
  /// intervention service's tick sequencer) knows which ticks carry a state.
  bool state_on_change = true;
  /// The per-robot topic, the batch, or both. In lockstep always per robot (robot_states_stream).
  RobotStatesStream robot_states = RobotStatesStream::kPerRobot;
};

struct SimConfig {
  ClockConfig clock;
  PublishConfig publish;
  RobotBodyConfig robot;
  LaserConfig laser;
  CameraConfig camera;
  FiducialConfig fiducial;
  OdometryConfig odometry;
  RayBackend rays = RayBackend::kGrid;
  ContactModel contact = ContactModel::kBullet;
  double command_timeout_s = 0.3;  ///< sim seconds without a command before a safe stop
  std::uint64_t noise_seed = 1;    ///< sensor-noise and drift seed
};

/// The actuator-state stream the sim writes and the services read: publish.robot_states in real
/// time; per robot in lockstep, whose readers (the intervention service's tick sequencer, the
/// trials) take the states per robot in tick order.
inline RobotStatesStream robot_states_stream(const SimConfig& s) {
  return s.clock.mode == ClockMode::kLockstep ? RobotStatesStream::kPerRobot : s.publish.robot_states;
}
/// Whether the sim writes the batch topic (rt/usar/sim_robot_states), which the services then
/// read instead of the per-robot one.
inline bool states_batched(const SimConfig& s) { return robot_states_stream(s) != RobotStatesStream::kPerRobot; }
/// Whether the sim writes the per-robot topic (rt/usar/sim_robot_state).
inline bool states_per_robot(const SimConfig& s) { return robot_states_stream(s) != RobotStatesStream::kBatch; }

/// Inputs of the chapter-5 environment generator (thesis 5.3.2, 5.4). Distances
/// between entities are measured centre to centre, except to voids (from the
/// void's footprint: its interior and walls) and to the arena walls (from their
/// inner faces).
struct GeneratorConfig {
  std::uint32_t seed = 1;
  double width_m = 20.0;
  double height_m = 20.0;
  double obstacle_coverage = 0.10;  ///< target fraction of the area covered by obstacles
  int max_voids = 20;
  int real_victims = 10;
  int negative_victims = 5;
  int robots = 3;
  double obstacle_size_m = 0.5;
  double void_min_m = 1.0;            ///< interior side lengths, drawn in whole obstacles (0.5 m steps)
  double void_max_m = 3.0;
  int void_min_openings = 1;
  int void_max_openings = 3;
  int void_opening_max_obstacles = 2;  ///< an opening is 1 .. this many wall obstacles wide
  double spacing_obstacle_void_m = 1.2;
  double spacing_obstacle_obstacle_m = 0.5;
  double spacing_victim_obstacle_m = 0.6;
  double spacing_victim_victim_m = 0.6;
  double spacing_robot_obstacle_m = 1.4;  ///< also from the arena walls (thesis 5.3.2)
  double spacing_robot_robot_m = 1.0;     ///< not in the thesis: keeps start poses apart
  double coverage_tolerance = 0.005;  ///< met within half a percentage point
};

/// Parameters of the environment-difficulty measures (thesis 5.3.3), defined in
/// docs/simulation.md ("Environment difficulty").
struct DifficultyConfig {
  double cell_m = 0.1;           ///< grid resolution of the potential and reachability
  double clearance_m = 0.2;      ///< a cell is free if its centre is this far from every box (half the robot's width)
  double influence_m = 1.28;     ///< obstacles repel within this distance (the thesis's "influence 1280", in mm)
  double repulsion_gain = 0.1;   ///< weight of the repulsive potential (per metre of attraction)
  double goal_radius_m = 0.3;    ///< a minimum this close to a victim is that goal, not a trap
  double merge_m = 0.5;          ///< trap cells closer than this form one basin
  double narrow_min_m = 0.4;     ///< a narrow passage is a gap a robot fits through (its width) ...
  double narrow_max_m = 1.0;     ///< ... that is narrower than this
  double narrow_link_m = 0.75;   ///< gaps whose midpoints are closer than this belong to one passage
  double cluster_cell_m = 4.0;   ///< quadrat side of the clustering index
};

enum class WorldSource { kGenerate, kFile };

struct WorldConfig {
  WorldSource source = WorldSource::kGenerate;
  std::string file;  ///< world YAML, when source = file (resolved against the profile's folder)
  GeneratorConfig generator;
  DifficultyConfig difficulty;  ///< how usar_worldgen rates worlds
  /// Whether obstacles block the camera's line of sight (the fiducial finder's
  /// always is). Default true: see docs/simulation.md for why.
  bool camera_occluded_by_obstacles = true;
};

}  // namespace usar::sim
