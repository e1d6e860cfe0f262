#pragma once

#include <usar_idl/behaviour.h>
#include <usar_idl/control.h>
#include <usar_idl/map.h>
#include <usar_idl/sensors.h>
#include <usar_idl/victims.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "robot_controller/core/controller.h"
#include "robot_controller/core/frame_watch.h"
#include "robot_controller/core/publish_schedule.h"
#include "robot_controller/core/start_hold.h"

namespace usar::controller {

/// One robot hosted by the controller node: its core, when it publishes, what it last answered
/// and the messages it reuses. Touched by the control thread only.
struct HostedRobot {
  HostedRobot(const std::string& robot_id, std::size_t index, std::size_t count, const ControllerConfig& cfg);

  /// A new simulation run: a fresh core (map, memories, FSM, the operator's inputs) on the last
  /// announced arena, as a controller started with the run would be; a map snapshot next and
  /// the behaviour set published again.
  void restart();

  std::string id;
  const ControllerConfig& config;
  std::unique_ptr<RobotController> core;
  PublishSchedule schedule;             ///< which outputs a tick publishes
  double arena_w = 0.0, arena_h = 0.0;  ///< the last announced arena
  ArenaWait arena_wait;                 ///< lockstep start: tick 0 waits for the arena
  std::optional<usar_msgs::msg::dds_::SensorFrame_> held_start_frame;  ///< lockstep start: the unanswered tick-0 frame
  bool has_tick = false;
  Tick last_tick = 0;
  SimTime last_stamp;
  StaleWatch stale;  ///< real time: frames that stopped
  std::uint64_t ticks = 0;
  std::uint32_t map_seq = 0;
  std::uint32_t published_revision = 0;
  usar_msgs::msg::dds_::VelocityCommand_ cmd;
  usar_msgs::msg::dds_::RobotStatus_ status;
  usar_msgs::msg::dds_::MapUpdate_ map_update;
  usar_msgs::msg::dds_::VictimCandidates_ candidates;
  usar_msgs::msg::dds_::BehaviourSet_ behaviour_set;
};

/// The robots of one controller process, in the order given, found by id.
class HostedRobots {
 public:
  HostedRobots(const std::vector<std::string>& ids, const ControllerConfig& cfg);

  /// The robot `id`, or nullptr when it is hosted elsewhere.
  HostedRobot* find(const std::string& id);
  /// The arena (WorldInfo, metres) for every robot.
  void set_arena(double width, double height);

  std::size_t size() const { return robots_.size(); }
  auto begin() { return robots_.begin(); }
  auto end() { return robots_.end(); }

 private:
  std::vector<std::unique_ptr<HostedRobot>> robots_;
  std::unordered_map<std::string, HostedRobot*> by_id_;
};

}  // namespace usar::controller
