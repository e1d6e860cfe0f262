#include "hmi_bridge/core/fleet_view.h"

#include <cstdio>

namespace usar::bridge {

void FleetView::update_status(const RobotSummary& s) {
  RobotSummary& r = robots_[s.robot_id];
  const int open = r.open_alerts;
  const std::string last = r.last_alert;
  r = s;
  r.open_alerts = open;
  r.last_alert = last;
}

void FleetView::alert_changed(const std::string& robot_id, bool opened, const std::string& message) {
  RobotSummary& r = robots_[robot_id];
  r.robot_id = robot_id;
  r.open_alerts += opened ? 1 : -1;
  if (r.open_alerts < 0) r.open_alerts = 0;
  if (opened) r.last_alert = message;
  if (r.open_alerts == 0) r.last_alert.clear();
}

std::vector<std::string> FleetView::status_lines() const {
  std::vector<std::string> lines;
  for (const auto& [id, r] : robots_) {
    char buf[512];
    const std::string state = !r.stop_reason.empty() ? "STOPPED: " + r.stop_reason
                              : r.open_alerts > 0    ? "NEEDS ATTENTION: " + r.last_alert
                                                     : "ok";
    std::snprintf(buf, sizeof buf, "%-10s t=%7.1fs (%6.2f,%6.2f) %5.2f m/s %s/%s %s", id.c_str(), r.stamp.seconds(),
                  r.pose.x, r.pose.y, r.linear, r.mode.c_str(), r.behaviour.c_str(), state.c_str());
    lines.emplace_back(buf);
  }
  return lines;
}

}  // namespace usar::bridge
