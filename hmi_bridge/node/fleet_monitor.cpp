#include "hmi_bridge/node/fleet_monitor.h"

#include "common/dds/convert.h"
#include "hmi_bridge/convert/bridge_convert.h"

namespace usar::bridge {

FleetMonitor::FleetMonitor(dds::Participant& participant, ConsoleServer& console, PathsConfig paths)
    : console_(console), writer_(participant, dds::topic::kFleet), fleet_(paths) {}

void FleetMonitor::update_status(const RobotStatus& s, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  fleet_.update_status(s, now);
}

void FleetMonitor::update_attention(const std::string& robot_id, Attention a, const std::string& message,
                                    int open_alerts) {
  std::lock_guard<std::mutex> lock(mutex_);
  fleet_.update_attention(robot_id, a, message, open_alerts);
}

void FleetMonitor::publish(Clock::time_point now, SimClock::Now clock, const std::string& controlled,
                           std::size_t map_bytes) {
  msg::FleetState_ f;
  f.stamp(dds::to_msg(clock.time));
  f.tick(clock.tick);
  f.controlled_robot(controlled);
  f.map_kib(static_cast<std::uint32_t>(map_bytes / 1024));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, r] : fleet_.robots()) f.robots().push_back(to_msg(r, fleet_.online(id, now, kStatusTimeout)));
  }
  writer_.write(f);
  console_.forward<msg::FleetState_PubSubType>(kChFleet, f, false, "fleet");
}

std::vector<foxglove::RobotViz> FleetMonitor::robot_viz(Clock::time_point now, const std::string& controlled) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fleet_.viz(now, controlled);
}

std::vector<Pose2D> FleetMonitor::poses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fleet_.poses();
}

std::vector<std::string> FleetMonitor::status_lines() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fleet_.status_lines();
}

}  // namespace usar::bridge
