#include "sim_service/node/ros2_streams.h"

#include "common/dds/convert.h"
#include "sim_service/node/sim_convert.h"

namespace usar::sim {

Ros2Streams::Ros2Streams(dds::Participant& p, const Simulation& sim, std::string map_frame)
    : map_frame_(std::move(map_frame)), clock_(p, dds::topic::kRosClock), tf_(p, dds::topic::kRosTf) {
  for (std::size_t i = 0; i < sim.robot_count(); ++i) {
    robot_ids_.push_back(sim.robot_id(i));
    scan_.push_back(std::make_unique<dds::Writer<sensor_msgs::msg::dds_::LaserScan_PubSubType>>(
        p, dds::per_robot(dds::topic::kRosScan, sim.robot_id(i))));
    odom_.push_back(std::make_unique<dds::Writer<nav_msgs::msg::dds_::Odometry_PubSubType>>(
        p, dds::per_robot(dds::topic::kRosOdom, sim.robot_id(i))));
  }
}

void Ros2Streams::write_robot(std::size_t robot, const Perception& perception) {
  scan_[robot]->write(to_ros_scan(robot_ids_[robot], perception));
  odom_[robot]->write(to_ros_odom(robot_ids_[robot], map_frame_, perception));
}

void Ros2Streams::write_clock_and_tf(SimTime now, const std::vector<Pose2D>& poses) {
  rosgraph_msgs::msg::dds_::Clock_ c;
  c.clock_(dds::to_msg(now));
  clock_.write(c);
  tf_.write(to_ros_tf(robot_ids_, poses, map_frame_, now));
}

}  // namespace usar::sim
