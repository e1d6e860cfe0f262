#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "common/core/geometry.h"

namespace usar::trials {

/// What the simulated operator knows of the arena, on a coarse grid: cells the
/// fleet's map shows as obstacles (grey or black), and the fleet's searched
/// area: cells some robot's camera has swept (inside its field of view and
/// range, with no known obstacle between), which is what the console's
/// searched-area layer shows. Cells searched and not obstacles are "seen free":
/// the only space the operator routes a robot through.
class OperatorGrid {
 public:
  OperatorGrid(double width_m, double height_m, double cell_m);

  std::uint32_t width() const { return nx_; }
  std::uint32_t height() const { return ny_; }
  double cell() const { return cell_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < static_cast<int>(nx_) && y < static_cast<int>(ny_); }
  /// Cell containing a world point (clamped into the grid).
  std::pair<int, int> cell_of(const Vec2& p) const;
  Vec2 centre(int x, int y) const { return {(x + 0.5) * cell_, (y + 0.5) * cell_}; }

  void clear_obstacles();
  void mark_obstacle(const Vec2& p);
  /// Clears the obstacle cells within `radius` of `p` (a robot's own body, which
  /// the other robots' lasers put on the map: the console draws it as a robot).
  void clear_obstacles_near(const Vec2& p, double radius);
  bool obstacle(int x, int y) const { return obstacle_[index(x, y)] != 0; }
  /// Marks every cell within `radius` of `p` explored.
  void mark_explored(const Vec2& p, double radius);
  /// Marks what a camera at `pose` sweeps: cells whose centre is within `range`
  /// and +-`half_fov` of the heading, on a line of sight that no obstacle cell
  /// blocks (the obstacle cell itself is seen). Returns how many cells were new.
  std::size_t mark_view(const Pose2D& pose, double half_fov, double range);
  bool explored(int x, int y) const { return explored_[index(x, y)] != 0; }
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
  /// Sets every cell of `layer` whose centre is within `radius` of `p`.
  void set_within(std::vector<std::uint8_t>& layer, const Vec2& p, double radius, std::uint8_t value);
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + static_cast<std::size_t>(x); }
  double width_, height_, cell_;
  double inflation_ = 0.0;  ///< the last inflate() radius
  std::uint32_t nx_, ny_;
  std::vector<std::uint8_t> obstacle_, explored_, blocked_;
};



}  // namespace usar::trials
