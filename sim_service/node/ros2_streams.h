#pragma once

#include <usar_idl/nav_msgsPubSubTypes.h>
#include <usar_idl/rosgraph_msgsPubSubTypes.h>
#include <usar_idl/sensor_msgsPubSubTypes.h>
#include <usar_idl/tf2_msgsPubSubTypes.h>

#include <memory>
#include <string>
#include <vector>

#include "common/core/perception.h"
#include "common/dds/endpoint.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {

/// The sim's ROS 2 standard streams (profile ros2.enabled; docs/topics.md): /clock, /tf, and
/// each robot's LaserScan and Odometry, from what the robots perceive (never ground truth).
class Ros2Streams {
 public:
  /// Creates the writers on `p` for every robot of `sim`; frames are children of `map_frame`.
  Ros2Streams(dds::Participant& p, const Simulation& sim, std::string map_frame);

  /// Writes robot `robot`'s scan and odometry from its perception of this tick.
  void write_robot(std::size_t robot, const Perception& perception);
  /// Writes /clock at `now` and /tf with every robot's perceived pose (`poses`, by robot index).
  void write_clock_and_tf(SimTime now, const std::vector<Pose2D>& poses);

 private:
  std::string map_frame_;
  std::vector<std::string> robot_ids_;
  dds::Writer<rosgraph_msgs::msg::dds_::Clock_PubSubType> clock_;
  dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType> tf_;
  std::vector<std::unique_ptr<dds::Writer<sensor_msgs::msg::dds_::LaserScan_PubSubType>>> scan_;
  std::vector<std::unique_ptr<dds::Writer<nav_msgs::msg::dds_::Odometry_PubSubType>>> odom_;
};

}  // namespace usar::sim
