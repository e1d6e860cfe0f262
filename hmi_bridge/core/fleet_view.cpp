#include "hmi_bridge/core/fleet_view.h"

#include <cstdio>

namespace usar::bridge {

const char* attention_name(Attention a) {
  switch (a) {
    case Attention::kOk: return "ok";
    case Attention::kNeedsAttention: return "needs attention";
    case Attention::kOperatorInControl: return "operator in control";
    case Attention::kOffline: return "offline";
  }
  return "?";
}

void FleetView::update_status(const RobotStatus& s, std::chrono::steady_clock::time_point now) {
  RobotSummary& r = robots_[s.robot_id];
  r.status = s;
  r.has_status = true;
  r.last_status = now;
  paths_.add(s.robot_id, s.stamp, s.pose.position());
}

void FleetView::update_attention(const std::string& id, Attention a, const std::string& message, int open_alerts) {
  RobotSummary& r = robots_[id];
  r.status.robot_id = id;
  r.attention = a;
  r.attention_message = message;
  r.open_alerts = open_alerts;
}

std::vector<Pose2D> FleetView::poses() const {
  std::vector<Pose2D> out;
  for (const auto& [id, r] : robots_)
    if (r.has_status) out.push_back(r.status.pose);
  return out;
}

bool FleetView::online(const std::string& id, std::chrono::steady_clock::time_point now,
                       std::chrono::steady_clock::duration timeout) const {
  auto it = robots_.find(id);
  return it != robots_.end() && it->second.has_status && now - it->second.last_status < timeout;
}

std::vector<foxglove::RobotViz> FleetView::viz(std::chrono::steady_clock::time_point now,
                                               const std::string& controlled) const {
  std::vector<foxglove::RobotViz> out;
  for (const auto& [id, r] : robots_) {
    if (!r.has_status) continue;
    foxglove::RobotViz v;
    v.robot_id = id;
    v.pose = r.status.pose;
    v.controlled = id == controlled;
    v.needs_attention = r.attention == Attention::kNeedsAttention;
    v.offline = !online(id, now, kStatusTimeout) || r.attention == Attention::kOffline;
    v.waypoints = r.status.waypoints;
    v.path = path(id);
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<std::string> FleetView::status_lines() const {
  std::vector<std::string> lines;
  for (const auto& [id, r] : robots_) {
    char buf[512];
    std::string state = attention_name(r.attention);
    if (!r.attention_message.empty()) state += ": " + r.attention_message;
    const RobotStatus& s = r.status;
    if (!s.stop_reason.empty()) state = "STOPPED: " + s.stop_reason;
    std::snprintf(buf, sizeof buf, "%-10s t=%7.1fs (%6.2f,%6.2f) %5.2f m/s %s/%s %s", id.c_str(), s.stamp.seconds(),
                  s.pose.x, s.pose.y, s.linear, control_mode_name(s.mode), s.behaviour.c_str(), state.c_str());
    lines.emplace_back(buf);
  }
  return lines;
}

}  // namespace usar::bridge
