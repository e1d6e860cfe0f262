#include "robot_controller/core/explore/frontier_explorer.h"

#include <cmath>

namespace usar::controller {

std::optional<Vec2> FrontierExplorer::choose(const SearchMap& map, const Pose2D& pose) const {
  const GridGeometry& g = map.geometry();
  const auto cells = static_cast<std::uint32_t>(g.cells());
  double best_cost = 0.0;
  std::optional<Vec2> best;
  const double min_d2 = cfg_.min_goal_distance_m * cfg_.min_goal_distance_m;
  for (std::uint32_t i = 0; i < cells; ++i) {
    if (map.flags(i) != 0) continue;  // searched, blocked or blacklisted: no frontier
    const Vec2 c = g.centre(i);
    const double dx = c.x() - pose.x, dy = c.y() - pose.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < min_d2) continue;
    if (best && d2 >= best_cost * best_cost) continue;  // cost >= distance: cannot win
    if (!map.frontier(i)) continue;
    const double d = std::sqrt(d2);
    const double cost = d + cfg_.turn_cost_m_per_rad * std::abs(wrap_angle(std::atan2(dy, dx) - pose.theta));
    if (!best || cost < best_cost) {
      best_cost = cost;
      best = c;
    }
  }
  return best;
}

std::optional<Vec2> FrontierExplorer::update(SearchMap& map, const Pose2D& pose, SimTime now) {
  if (goal_) {
    const double d = pose.distance_to(*goal_);
    if (d < best_distance_ - cfg_.progress_m) {
      best_distance_ = d;
      progress_at_ = now;
    }
    bool keep = !map.searched(*goal_) && !map.blocked(*goal_) && d >= cfg_.min_goal_distance_m &&
                (now - chosen_at_).seconds() < cfg_.reselect_s;
    if ((now - progress_at_).seconds() > cfg_.progress_timeout_s) {
      map.blacklist(*goal_, cfg_.blacklist_radius_m);
      ++blacklisted_;
      keep = false;
    }
    if (keep) return goal_;
  }
  const std::optional<Vec2> previous = goal_;
  goal_ = choose(map, pose);
  chosen_at_ = now;
  // Re-choosing the same spot (the periodic re-selection) keeps the progress clock running.
  if (goal_ && !(previous && (*previous - *goal_).norm() < 1e-9)) {
    best_distance_ = pose.distance_to(*goal_);
    progress_at_ = now;
  }
  return goal_;
}

}  // namespace usar::controller
