#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/searched_area.h"

namespace usar::trials {

/// What the simulated operator knows of the arena, on a coarse grid: cells the
/// fleet's map shows as obstacles (grey or black), and the fleet's searched
/// area: cells some robot's camera has swept (inside its field of view and
/// range, with no known obstacle between), kept by the one SearchedArea
/// (common/core/searched_area.h) the bridge publishes and the console draws.
/// Cells searched and not obstacles are "seen free": the only space the
/// operator routes a robot through.
class OperatorGrid {
 public:
  OperatorGrid(double width_m, double height_m, double cell_m);

  std::uint32_t width() const { return area_.width(); }
  std::uint32_t height() const { return area_.height(); }
  double cell() const { return area_.cell(); }
  bool inside(int x, int y) const { return area_.inside(x, y); }
  /// Cell containing a world point (clamped into the grid).
  std::pair<int, int> cell_of(const Vec2& p) const { return area_.cell_of(p); }
  Vec2 centre(int x, int y) const { return area_.centre(x, y); }

  /// The obstacle and searched layers (SearchedArea::look() updates both).
  SearchedArea& area() { return area_; }
  const SearchedArea& area() const { return area_; }
  void clear_obstacles() { area_.clear_obstacles(); }
  void mark_obstacle(const Vec2& p) { area_.mark_obstacle(p); }
  /// Clears the obstacle cells within `radius` of `p` (a robot's own body, which
  /// the other robots' lasers put on the map: the console draws it as a robot).
  void clear_obstacles_near(const Vec2& p, double radius) { area_.clear_obstacles_near(p, radius); }
  bool obstacle(int x, int y) const { return area_.obstacle(x, y); }
  /// Marks every cell within `radius` of `p` explored.
  void mark_explored(const Vec2& p, double radius) { area_.mark_searched(p, radius); }
  /// Marks what a camera at `pose` sweeps (SearchedArea::mark_view()). Returns how many cells were new.
  std::size_t mark_view(const Pose2D& pose, double half_fov, double range) {
    return area_.mark_view(pose, half_fov, range);
  }
  bool explored(int x, int y) const { return area_.searched(x, y); }
  double explored_fraction() const;

  /// Cells within `r` of an obstacle, or outside the arena margin, are not traversable
  /// (except near a path's start, see path_to()).
  void inflate(double r);
  bool blocked(int x, int y) const { return blocked_[index(x, y)] != 0; }

  /// Shortest 8-connected path of traversable cells from `from` to the
  /// nearest cell satisfying `goal` (Dijkstra, ties broken deterministically);
  /// empty if none is reachable within `max_cells` expansions. Within one
  /// inflation radius (plus a cell) of the start, blocked cells that are not
  /// obstacles are traversable: a robot that stands closer to an obstacle than
  /// the clearance (after avoiding it, or wedged) can still be routed away.
  /// With `known_only`, the path crosses only explored cells (seen free): an
  /// unexplored cell can end it but is never passed through.
  std::vector<Vec2> path_to(const Vec2& from, const std::function<bool(int, int)>& goal, std::size_t max_cells = 200000,
                            bool known_only = false) const;

  /// Path through seen-free space to the nearest reachable unexplored cell
  /// that borders an explored one (a frontier), at least `min_distance` away.
  std::vector<Vec2> path_to_frontier(const Vec2& from, double min_distance = 0.0) const;

  /// Path through seen-free space to the nearest cell at least `distance`
  /// from `from` (a way out for a robot that is stuck there).
  std::vector<Vec2> path_away(const Vec2& from, double distance) const;

  /// The waypoints a person would click for a cell path: only where it must
  /// turn. From each click, the next is the farthest point of the path that a
  /// straight leg of at most `max_leg` reaches through passable, explored cells
  /// (the path's own start zone counts as passable); the path's end is always
  /// clicked.
  std::vector<Vec2> route_clicks(const std::vector<Vec2>& path, double max_leg) const;

  /// True if `p` lies in a cell the map shows as an obstacle, or within
  /// `clearance` of one.
  bool near_obstacle(const Vec2& p, double clearance) const;

  /// Fraction of the explored cells that are obstacle cells: what a person
  /// reads off the map as "how cluttered is it here". 0 with nothing explored.
  double obstacle_fraction_explored() const;
  std::size_t explored_cells() const;

 private:
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width() + static_cast<std::size_t>(x); }
  SearchedArea area_;
  double inflation_ = 0.0;  ///< the last inflate() radius
  std::vector<std::uint8_t> blocked_;
};



}  // namespace usar::trials
