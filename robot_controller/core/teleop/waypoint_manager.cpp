#include "robot_controller/core/teleop/waypoint_manager.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

WaypointManager::WaypointManager(const TeleopConfig& cfg)
    : cfg_(cfg), gain_(cfg.waypoint_gain), ring_(static_cast<std::size_t>(std::max(1, cfg.max_waypoints))) {}

CommandResult WaypointManager::add(const std::vector<Vec2>& points, const std::optional<std::pair<Vec2, Vec2>>& bounds) {
  if (points.empty()) return CommandResult::refused("WAYPOINT_ADD needs at least one point");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2& p = points[i];
    const std::string which = "waypoint " + std::to_string(i + 1) + " (" + format_number(p.x()) + ", " +
                              format_number(p.y()) + ")";
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return CommandResult::refused(which + " is not a finite point");
    if (bounds && (p.x() < bounds->first.x() || p.y() < bounds->first.y() || p.x() > bounds->second.x() ||
                   p.y() > bounds->second.y()))
      return CommandResult::refused(which + " is outside the arena [" + format_number(bounds->first.x()) + ", " +
                                    format_number(bounds->second.x()) + "] x [" + format_number(bounds->first.y()) +
                                    ", " + format_number(bounds->second.y()) + "] m");
  }
  if (size_ + points.size() > ring_.size())
    return CommandResult::refused("the waypoint queue holds at most " + std::to_string(ring_.size()) + " points (" +
                                  std::to_string(size_) + " queued, " + std::to_string(points.size()) + " more asked)");
  for (const Vec2& p : points) {
    ring_[(head_ + size_) % ring_.size()] = p;
    ++size_;
  }
  return CommandResult::ok();
}

void WaypointManager::clear() {
  head_ = 0;
  size_ = 0;
}

CommandResult WaypointManager::set_gain(double gain) {
  if (!std::isfinite(gain) || gain < 0.0 || gain > 1000.0)
    return CommandResult::refused("waypoint gain = " + format_number(gain) + " is out of range (allowed: 0 .. 1000)");
  gain_ = gain;
  return CommandResult::ok();
}

int WaypointManager::update(const Vec2& position) {
  int n = 0;
  while (size_ > 0 && (ring_[head_] - position).norm() <= cfg_.waypoint_reached_m) {
    head_ = (head_ + 1) % ring_.size();
    --size_;
    ++reached_;
    ++n;
  }
  return n;
}

ActionVector WaypointManager::vector(const Pose2D& pose) const {
  if (size_ == 0) return {};
  const Vec2& w = ring_[head_];
  const double d = pose.distance_to(w);
  double m = gain_;
  if (cfg_.waypoint_slow_radius_m > 0.0) m *= std::min(1.0, d / cfg_.waypoint_slow_radius_m);
  return ActionVector::polar(m, pose.bearing_to(w));
}

}  // namespace usar::controller
