#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"

namespace usar::bridge {

/// What the bridge knows about one robot, from its status and alerts.
struct RobotSummary {
  std::string robot_id;
  Tick tick = 0;
  SimTime stamp;
  Pose2D pose;
  std::string mode;
  std::string behaviour;
  std::string fsm_state;
  double linear = 0.0;
  double angular = 0.0;
  std::string stop_reason;
  int open_alerts = 0;
  std::string last_alert;
};

/// Fleet aggregation: the latest summary of every robot.
class FleetView {
 public:
  void update_status(const RobotSummary& s);
  void alert_changed(const std::string& robot_id, bool opened, const std::string& message);
  const std::map<std::string, RobotSummary>& robots() const { return robots_; }
  /// One line per robot: "robot_1  (3.20, 4.10)  0.42 m/s  weighted/explore  ok".
  std::vector<std::string> status_lines() const;

 private:
  std::map<std::string, RobotSummary> robots_;
};

}  // namespace usar::bridge
