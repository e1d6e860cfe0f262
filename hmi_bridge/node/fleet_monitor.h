#pragma once

#include <usar_idl/fleetPubSubTypes.h>

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "common/dds/endpoint.h"
#include "hmi_bridge/core/fleet_view.h"
#include "hmi_bridge/core/foxglove/viz.h"
#include "hmi_bridge/node/console_server.h"
#include "hmi_bridge/node/sim_clock.h"

namespace usar::bridge {

/// The fleet's aggregate as the bridge sees it (FleetView: every robot's status, attention and
/// path), updated from the DDS threads, and published as rt/usar/fleet. Thread-safe; its lock
/// is held only around the view, never across a call into another class.
class FleetMonitor {
 public:
  using Clock = std::chrono::steady_clock;

  FleetMonitor(dds::Participant& participant, ConsoleServer& console, PathsConfig paths = {});

  void update_status(const RobotStatus& s, Clock::time_point now);
  void update_attention(const std::string& robot_id, Attention a, const std::string& message, int open_alerts);
  /// Writes the fleet state at `now`, stamped with `clock`; `controlled` is the operator's robot,
  /// `map_bytes` what the bridge's maps hold (MergedMapPublisher::map_bytes()).
  void publish(Clock::time_point now, SimClock::Now clock, const std::string& controlled, std::size_t map_bytes);
  /// The robots with a status, for the Foxglove scene and transforms.
  std::vector<foxglove::RobotViz> robot_viz(Clock::time_point now, const std::string& controlled) const;
  /// The pose of every robot with a status (the searched area's cameras).
  std::vector<Pose2D> poses() const;
  /// One log line per robot (FleetView::status_lines()).
  std::vector<std::string> status_lines() const;

 private:
  ConsoleServer& console_;
  dds::Writer<usar_msgs::msg::dds_::FleetState_PubSubType> writer_;
  mutable std::mutex mutex_;  ///< guards fleet_
  FleetView fleet_;
};

}  // namespace usar::bridge
