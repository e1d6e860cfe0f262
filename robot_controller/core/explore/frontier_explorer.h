#pragma once

#include <optional>

#include "common/core/sim_time.h"
#include "robot_controller/core/controller_config.h"
#include "robot_controller/core/explore/search_map.h"

namespace usar::controller {

/// Chooses move-to-goal's goal while exploring: the frontier cell of the
/// robot's searched map (search_map.h) with the lowest cost
///
///   cost = distance + explore.turn_cost_m_per_rad * |bearing|
///
/// among frontiers at least explore.min_goal_distance_m away (a greedy
/// nearest-frontier strategy that prefers what lies ahead, so the robot sweeps
/// rather than zig-zags). The goal is kept until it is searched, blocked or
/// reached (and held kMinHoldS), or explore.reselect_s passes; a goal the robot has not got
/// explore.progress_m closer to within explore.progress_timeout_s (behind a
/// wall, inside a closed void) is blacklisted with a radius of
/// explore.blacklist_radius_m. No goal when no frontier is left.
class FrontierExplorer {
 public:
  /// A reached or searched goal is replaced no sooner than this after it was chosen (s).
  static constexpr double kMinHoldS = 0.5;

  explicit FrontierExplorer(const ExploreConfig& cfg) : cfg_(cfg) {}

  /// Called in the control loop once per cycle. A re-selection scans the
  /// search map (~7,000 cells for a 20 m arena), at most once per cycle.
  std::optional<Vec2> update(SearchMap& map, const Pose2D& pose, SimTime now);
  /// Forgets the current goal (e.g. after the robot was teleoperated elsewhere).
  void drop() { goal_.reset(); }

  std::optional<Vec2> goal() const { return goal_; }
  /// Goals given up so far.
  std::uint32_t blacklisted() const { return blacklisted_; }

 private:
  std::optional<Vec2> choose(const SearchMap& map, const Pose2D& pose) const;
  ExploreConfig cfg_;
  std::optional<Vec2> goal_;
  SimTime chosen_at_;
  SimTime progress_at_;
  double best_distance_ = 0.0;
  std::uint32_t blacklisted_ = 0;
};

}  // namespace usar::controller
