#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/perception.h"
#include "common/core/robot_status.h"
#include "common/core/sim_time.h"
#include "common/core/victims.h"
#include "intervention/core/intervention_config.h"

namespace usar::intervention {

// What the intervention service knows about each robot, as plain data the
// recognisers read (thesis 4.7.4: the perception memory). Everything here is
// something the service perceived on the robots' and the sim's public topics;
// none of it is ground truth.

/// One perception cycle of a robot: what its sensors reported for tick `tick`
/// and the command its controller answered that tick with.
struct MemoryCycle {
  Tick tick = 0;
  SimTime stamp;                  ///< sim time of the tick
  Pose2D pose;                    ///< odometry
  double measured_linear = 0.0;   ///< m/s, odometry
  double measured_angular = 0.0;  ///< rad/s, odometry
  Velocity commanded;             ///< the controller's command answering this tick
  bool has_command = false;
  std::vector<std::uint32_t> fiducials;  ///< landmark (beacon) ids sensed this cycle
};

/// A run of sightings of one landmark: the cycles in which it was sensed, with
/// gaps shorter than LandmarkLog::kRunGap bridged (a lost frame, a flicker at
/// the edge of the field of view).
struct SightingRun {
  SimTime first;
  SimTime last;
};

/// Every landmark a robot has sensed since the service started, as runs of
/// sightings (the thesis's "how many times it has sensed a landmark and how
/// much time has elapsed since the last time"). Recognisers decide what counts
/// as one visit (confused: runs closer together than its revisit gap merge).
class LandmarkLog {
 public:
  /// Sightings this close together belong to the same run.
  static constexpr SimTime kRunGap = SimTime::from_ms(500);
  /// Runs kept per landmark; older runs are dropped and only counted.
  static constexpr std::size_t kMaxRuns = 4096;

  struct Landmark {
    std::deque<SightingRun> runs;   ///< oldest first
    std::uint64_t dropped_runs = 0; ///< runs forgotten beyond kMaxRuns
  };

  /// Records that landmark `id` was sensed at `t` (t non-decreasing per landmark).
  void record(std::uint32_t id, SimTime t);
  const std::map<std::uint32_t, Landmark>& landmarks() const { return landmarks_; }

 private:
  std::map<std::uint32_t, Landmark> landmarks_;
};

/// An object of interest from the robot's victim perceptual schema.
struct ObjectOfInterest {
  Vec2 position = Vec2::Zero();  ///< world frame estimate, m
  double range = 0.0;            ///< m from the robot
  double bearing = 0.0;          ///< rad, robot frame
  VictimLabel classified = VictimLabel::kUnknown;  ///< the robot's own call (within 1 m)
  std::uint32_t sightings = 0;
};

/// What the service knows about the robot's controller process.
struct ControllerLink {
  bool has_status = false;        ///< a status was ever received
  Tick last_status_tick = 0;      ///< tick the newest status answered
  SimTime last_status_stamp;
  bool has_command = false;
  Tick last_command_tick = 0;     ///< tick the newest velocity command answered
  std::string writer;             ///< the DDS writer that published the newest status
  bool alive = true;              ///< that writer's DDS liveliness
  SimTime lost_at;                ///< when liveliness was lost (sim time)
  ControlMode mode = ControlMode::kUnknown;
  double operator_input_age = -1.0;  ///< s since the last operator input; < 0 = never
  /// The newest tick the controller answered (status or command).
  Tick last_answer_tick() const {
    if (has_status && has_command) return std::max(last_status_tick, last_command_tick);
    return has_status ? last_status_tick : last_command_tick;
  }
};

/// The simulation's view of the robot's actuators.
struct SimActuatorState {
  bool known = false;
  Tick tick = 0;
  bool safe_stopped = false;
  std::string stop_reason;
  Tick last_command_tick = 0;
};

/// An alert of this robot that is open (raised or acknowledged) right now.
struct OpenAlertRef {
  std::uint64_t id = 0;
  std::string recogniser;
  std::string kind;
  Severity severity = Severity::kWarning;
  SimTime raised_at;
  bool acknowledged = false;
};

/// The perception memory of one robot: its last `depth` cycles of perceptions
/// and commands (thesis: five), plus the longer-lived facts recognisers need
/// (landmark sightings, objects of interest, controller and actuator state,
/// the robot's open alerts).
class PerceptionMemory {
 public:
  explicit PerceptionMemory(std::string robot_id = {}, std::size_t depth = 5);

  /// Appends a new cycle (dropping the oldest beyond the depth) and records its landmark sightings.
  void push(MemoryCycle c);
  /// Attaches the command answering `tick`. False if that cycle is no longer (or not yet) in memory.
  bool set_command(Tick tick, const Velocity& v);

  const std::string& robot_id() const { return robot_id_; }
  std::size_t size() const { return cycles_.size(); }
  std::size_t depth() const { return depth_; }
  bool empty() const { return cycles_.empty(); }
  /// i = 0 is the newest cycle, i = 1 the one before, ... (i < size()).
  const MemoryCycle& ago(std::size_t i) const { return cycles_[cycles_.size() - 1 - i]; }
  const MemoryCycle& newest() const { return cycles_.back(); }
  /// Sim time the robot was first perceived.
  SimTime first_seen() const { return first_seen_; }

  const LandmarkLog& landmarks() const { return landmarks_; }

  // Facts other topics deliver; the service keeps them current.
  std::vector<ObjectOfInterest> objects_of_interest;
  SimTime objects_stamp;         ///< sim time of the newest candidates list
  bool has_objects = false;
  ControllerLink controller;
  SimActuatorState actuator;
  std::vector<OpenAlertRef> open_alerts;

 private:
  std::string robot_id_;
  std::size_t depth_;
  std::deque<MemoryCycle> cycles_;
  LandmarkLog landmarks_;
  SimTime first_seen_;
  bool seen_ = false;
};

/// A victim some operator (or the fleet's registry) has labelled.
struct LabelledVictim {
  std::uint32_t victim_id = 0;
  Vec2 position = Vec2::Zero();
  VictimLabel label = VictimLabel::kUnknown;
};

/// What the service knows about the fleet as a whole.
struct SharedKnowledge {
  SimTime now;                ///< newest sim time perceived (clock or sensor frames)
  Tick tick = 0;              ///< newest sim tick perceived
  bool has_clock = false;     ///< rt/usar/clock was heard
  /// The clock is in lockstep: the simulation cannot run ahead of a controller
  /// (it waits for every robot's command), so a tick lag seen here is this
  /// service's own backlog, not a silent controller.
  bool lockstep = false;
  double tick_period_s = 0.1; ///< s of sim time per tick
  std::map<std::uint32_t, LabelledVictim> registry;  ///< labelled victims by id
  std::string controlled_robot;  ///< the operator's selected robot ("" = none)
  double liveliness_lease_s = 1.0;  ///< the controllers' DDS liveliness lease (for messages)
};

}  // namespace usar::intervention
