#include "robot_controller/core/explore/frontier_explorer.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

std::optional<Vec2> FrontierExplorer::choose(const SearchMap& map, const Pose2D& pose) const {
  // Rings of cells around the robot's cell, outwards: a cell on ring r is at
  // least (r - 1) cells away and cost >= distance, so the search stops as soon
  // as no farther ring can beat the best frontier found (usually a few metres out).
  const GridGeometry& g = map.geometry();
  const double cell = g.resolution;
  const int cx = static_cast<int>(std::floor((pose.x - g.origin_x) / cell));
  const int cy = static_cast<int>(std::floor((pose.y - g.origin_y) / cell));
  const int rmax = std::max({cx + 1, g.width - cx, cy + 1, g.height - cy});
  const double min_d2 = cfg_.min_goal_distance_m * cfg_.min_goal_distance_m;
  double best_cost = 0.0;
  std::optional<Vec2> best;
  auto consider = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) return;
    if (map.flags(x, y) != 0) return;  // searched, blocked or blacklisted: no frontier
    const auto i = static_cast<std::uint32_t>(y * g.width + x);
    const Vec2 c = g.centre(i);
    const double dx = c.x() - pose.x, dy = c.y() - pose.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < min_d2) return;
    if (best && d2 >= best_cost * best_cost) return;  // cost >= distance: cannot win
    if (!map.frontier(i)) return;
    const double cost = std::sqrt(d2) + cfg_.turn_cost_m_per_rad * std::abs(wrap_angle(std::atan2(dy, dx) - pose.theta));
    if (!best || cost < best_cost) {
      best_cost = cost;
      best = c;
    }
  };
  for (int r = 0; r <= rmax; ++r) {
    if (best && (r - 1) * cell >= best_cost) break;
    if (r == 0) {
      consider(cx, cy);
      continue;
    }
    for (int x = cx - r; x <= cx + r; ++x) {
      consider(x, cy - r);
      consider(x, cy + r);
    }
    for (int y = cy - r + 1; y <= cy + r - 1; ++y) {
      consider(cx - r, y);
      consider(cx + r, y);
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
    // A goal that has been seen (searched) is replaced, but at most every
    // kMinHoldS: the robot keeps heading the same way meanwhile, and the
    // search-map scan is not repeated every cycle.
    const double held = (now - chosen_at_).seconds();
    const bool done = map.searched(*goal_) || map.blocked(*goal_) || d < cfg_.min_goal_distance_m;
    bool keep = held < cfg_.reselect_s && !(done && held >= kMinHoldS);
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
