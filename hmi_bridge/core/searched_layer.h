#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/occupancy_grid.h"
#include "common/core/searched_area.h"
#include "common/core/sim_time.h"
#include "hmi_bridge/core/bridge_config.h"
#include "hmi_bridge/core/merged_map.h"

namespace usar::bridge {

/// The fleet's searched area as the bridge publishes it (rt/usar/searched_area, the console's
/// searched layer): at every look, the robots' poses (from their statuses) and the merged map's
/// grey and black cells at the layer's resolution go through SearchedArea::look(), the one
/// sweep the simulated operator plans from too. Plain C++, not thread-safe.
class SearchedLayer {
 public:
  explicit SearchedLayer(SearchedConfig config) : config_(config) {}

  /// The arena (the world's description, m); a new size starts the layer afresh.
  void set_arena(double width_m, double height_m);
  /// One look at `now`: the merged map's cells shown at `now` occlude, `poses` see. No-op before
  /// set_arena().
  void look(const MergedMap& map, Tick now, const std::vector<Pose2D>& poses);

  /// The layer's grid (origin (0, 0), cell_m cells over the arena); none before set_arena().
  std::optional<GridGeometry> geometry() const;
  /// The cells searched since the last call (row-major indices), each with value 1.
  void take_changes(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values);
  /// Every searched cell, each with value 1.
  void snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const;
  /// The layer itself (tests, the equality with the operator's grid).
  const SearchedArea* area() const { return area_ ? &*area_ : nullptr; }

 private:
  SearchedConfig config_;
  std::optional<SearchedArea> area_;
};

/// A point of a robot's recent path: where (m) and when (sim time).
struct PathPoint {
  SimTime stamp;
  Vec2 position;
};

/// Each robot's recent path: the poses of its statuses, a new point only `spacing_m` from the
/// last one (decimation), at most `window_s` of sim time and `max_points` points (the oldest go
/// first): what the Foxglove scene (/viz/scene) draws of each robot.
class RecentPaths {
 public:
  explicit RecentPaths(PathsConfig config = {}) : config_(config) {}
  /// A robot's pose at `stamp`. A stamp older than the path's last point (a restarted sim) starts it afresh.
  void add(const std::string& robot_id, SimTime stamp, const Vec2& position);
  /// The robot's path, oldest first; empty for an unknown robot.
  const std::deque<PathPoint>& path(const std::string& robot_id) const;
  /// The path's positions, oldest first.
  std::vector<Vec2> positions(const std::string& robot_id) const;
  const std::map<std::string, std::deque<PathPoint>>& all() const { return paths_; }

 private:
  PathsConfig config_;
  std::map<std::string, std::deque<PathPoint>> paths_;
};

}  // namespace usar::bridge
