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
/// A region of unsearched space that a route through seen-free space reaches: one 8-connected
/// component of frontier cells (unsearched, not obstacles, next to seen-free space), with the
/// unsearched area behind it that a camera arriving there could sweep, and the route to its
/// nearest cell.
struct FrontierRegion {
  std::vector<std::uint32_t> cells;  ///< its frontier cells (row-major indices), in discovery order
  std::size_t frontier_cells = 0;
  double unsearched_m2 = 0;          ///< unsearched, non-obstacle area connected to it within the view range
  double route_m = 0;                ///< length of the route to its nearest cell
  double worth = 0;                  ///< new area per metre driven (see frontier_regions())
  std::vector<Vec2> path;            ///< the route, cell centres from the start to its nearest cell
};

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

  /// The frontier regions reachable from `from` through seen-free space (their nearest cell at
  /// least `min_distance` away, as the crow flies), in row-major order of their first cell. A
  /// region's unsearched area counts the unsearched, non-obstacle cells joined to its frontier
  /// through unsearched space within `view_range` (m) of a frontier cell: what a camera of that
  /// range sees on arriving, from what the map shows (known walls bound it, unknown space does
  /// not). Its worth is the area per metre a robot drives to sweep it: area / (route + area /
  /// swath), with swath = 2 x view_range (the camera's sweep while driving, of the order of its
  /// wedge's width): a small pocket is worth little however near, and of two large regions the
  /// nearer is worth more.
  std::vector<FrontierRegion> frontier_regions(const Vec2& from, double min_distance, double view_range) const;

  /// Route to the frontier region worth most (frontier_regions()), preferring regions none of
  /// the `claimed` points (other robots' destinations) lies within `view_range` of; empty if no
  /// region is reachable. How a person at the console picks a destination from the whole map.
  std::vector<Vec2> path_to_best_region(const Vec2& from, double min_distance, double view_range,
                                        const std::vector<Vec2>& claimed = {}) const;

  /// Whether some unsearched cell lies within a route of `route_m` (m) from `from` through
  /// seen-free space; false once the neighbourhood is searched out.
  bool unsearched_within(const Vec2& from, double route_m) const;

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
  /// Dijkstra from `from` (see path_to()): fills `dist` (in cells) and `prev`; returns the first
  /// cell satisfying `goal`, or -1.
  std::int32_t search(const Vec2& from, const std::function<bool(int, int)>& goal, std::size_t max_cells,
                      bool known_only, std::vector<double>& dist, std::vector<std::int32_t>& prev) const;
  /// The cell path from the search's start to `end`.
  std::vector<Vec2> trace(std::int32_t end, const std::vector<std::int32_t>& prev) const;
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width() + static_cast<std::size_t>(x); }
  SearchedArea area_;
  double inflation_ = 0.0;  ///< the last inflate() radius
  std::vector<std::uint8_t> blocked_;
};



}  // namespace usar::trials
