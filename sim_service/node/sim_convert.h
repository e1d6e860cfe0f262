#pragma once

#include <usar_idl/nav_msgs.h>
#include <usar_idl/sensor_msgs.h>
#include <usar_idl/sensors.h>
#include <usar_idl/sim.h>
#include <usar_idl/control.h>
#include <usar_idl/tf2_msgs.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <optional>
#include <string>

#include "common/core/perception.h"
#include "system/profile/profile.h"
#include "sim_service/core/command_intake.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {

// Core <-> IDL conversions of the simulation node, one place each.

void fill_state(const std::string& robot_id, Tick tick, SimTime now, const ActuatorState& a,
                usar_msgs::msg::dds_::SimRobotState_& out);
/// One sample of rt/usar/sim_robot_states: the states of one tick, each element filled by
/// fill_state exactly as the robot's rt/usar/sim_robot_state sample, in the order they are added.
/// The elements' buffers are reused from tick to tick.
class StateBatch {
 public:
  explicit StateBatch(std::string source) { msg_.source(std::move(source)); }
  /// Starts the batch of tick `tick` (empty).
  void begin(Tick tick) {
    msg_.tick(tick);
    used_ = 0;
  }
  /// Adds robot `robot_id`'s state as fill_state writes it.
  void add(const std::string& robot_id, Tick tick, SimTime now, const ActuatorState& a) {
    if (used_ == msg_.states().size()) msg_.states().emplace_back();
    fill_state(robot_id, tick, now, a, msg_.states()[used_++]);
  }
  bool empty() const { return used_ == 0; }
  /// The sample to write: the states added since begin().
  const usar_msgs::msg::dds_::SimRobotStates_& sample() {
    msg_.states().resize(used_);
    return msg_;
  }

 private:
  usar_msgs::msg::dds_::SimRobotStates_ msg_;
  std::size_t used_ = 0;
};

void fill_truth(const std::string& robot_id, Tick tick, const TruthState& t, usar_msgs::msg::dds_::GroundTruthRobot_& out);

usar_msgs::msg::dds_::WorldInfo_ to_world_info(const Simulation& sim, const Profile& p, const std::string& run_id);
usar_msgs::msg::dds_::WorldDescription_ to_world_description(const World& w, const std::string& run_id,
                                                             const std::string& yaml);

/// A velocity command for the intake: `robot` is the index of the robot it names (-1 unknown),
/// `partition_robot` the robot whose partition it came through (secure profile).
IncomingCommand to_incoming(const usar_msgs::msg::dds_::VelocityCommand_& c, int robot,
                            std::optional<std::size_t> partition_robot, const eprosima::fastdds::dds::SampleInfo& info,
                            LoopProbe::TimePoint read_at);

/// The clock sample of tick `tick` at `now`; `lockstep` and the clock's settings from `p`.
void fill_clock(Tick tick, SimTime now, const Profile& p, double achieved_rate, std::uint64_t lockstep_timeouts,
                const std::string& run_id, usar_msgs::msg::dds_::SimClock_& out);

sensor_msgs::msg::dds_::LaserScan_ to_ros_scan(const std::string& robot_id, const Perception& p);
nav_msgs::msg::dds_::Odometry_ to_ros_odom(const std::string& robot_id, const std::string& map_frame, const Perception& p);
/// map -> <robot>/base_link for every robot, from the poses the robots perceive (odometry, not ground truth).
tf2_msgs::msg::dds_::TFMessage_ to_ros_tf(const std::vector<std::string>& robot_ids, const std::vector<Pose2D>& poses,
                                          const std::string& map_frame, SimTime now);

}  // namespace usar::sim
