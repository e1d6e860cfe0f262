#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/tiled_grid.h"

namespace usar {

/// Where a robot has been counts as searched within this radius (its own footprint).
inline constexpr double kSearchedTrailRadiusM = 0.2;
/// A robot on the map is its 40 cm body, corners included: the other robots' lasers put it on
/// the map as obstacle cells, which neither hide what lies behind nor block a route.
inline constexpr double kSearchedBodyRadiusM = 0.3;

/// A camera's half field of view (rad) from its full field of view (degrees).
inline double searched_half_fov(double camera_fov_deg) { return 0.5 * camera_fov_deg * kPi / 180.0; }

/// The fleet's searched area: cells of a `width_m` x `height_m` arena (origin at (0, 0)) that some
/// robot's camera has swept, inside its field of view and range, on a line of sight no known
/// obstacle cell blocks; merged across robots, never forgotten. It also holds the obstacle cells
/// of the latest look (the merged map's grey and black cells at this grid's resolution), which
/// occlude the camera and which the operator plans around. Sparse (TiledGrid): memory grows with
/// the area searched and the obstacles seen, not with the arena.
///
/// The one implementation of the searched-area layer: the bridge maintains and publishes it
/// (hmi_bridge/core/searched_layer.h), the simulated operator plans from it (trials/core/planner.h).
class SearchedArea {
 public:
  SearchedArea(double width_m, double height_m, double cell_m);

  std::uint32_t width() const { return nx_; }   ///< cells along x
  std::uint32_t height() const { return ny_; }  ///< cells along y
  double cell() const { return cell_; }         ///< m per cell side
  double width_m() const { return width_; }
  double height_m() const { return height_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < static_cast<int>(nx_) && y < static_cast<int>(ny_); }
  /// Cell containing a world point (clamped into the grid).
  std::pair<int, int> cell_of(const Vec2& p) const;
  /// World position (m) of a cell's centre.
  Vec2 centre(int x, int y) const { return {(x + 0.5) * cell_, (y + 0.5) * cell_}; }

  /// Forgets every obstacle cell.
  void clear_obstacles();
  /// Marks the cell containing `p` an obstacle (points outside the arena are ignored).
  void mark_obstacle(const Vec2& p);
  /// Clears the obstacle cells whose centre is within `radius` (m) of `p`.
  void clear_obstacles_near(const Vec2& p, double radius);
  bool obstacle(int x, int y) const { return obstacles_.get(x, y) != 0; }

  /// Marks every cell whose centre is within `radius` (m) of `p` searched.
  void mark_searched(const Vec2& p, double radius);
  /// Marks what a camera at `pose` sweeps: cells whose centre is within `range` (m) and
  /// +-`half_fov` (rad) of the heading, on a line of sight that no obstacle cell blocks (the
  /// obstacle cell itself is seen). Returns how many cells were new.
  std::size_t mark_view(const Pose2D& pose, double half_fov, double range);
  bool searched(int x, int y) const { return searched_.get(x, y) != 0; }
  /// Cells searched so far.
  std::size_t searched_cells() const { return searched_count_; }
  /// Searched cells that are obstacle cells now.
  std::size_t searched_obstacle_cells() const;

  /// One look at the fleet: the obstacle cells become those containing `obstacles` (world
  /// points, m), less the robots' bodies (kSearchedBodyRadiusM); then, robot by robot, its
  /// footprint (kSearchedTrailRadiusM) and its camera's wedge (`half_fov` rad, `range` m) are
  /// marked searched. Returns, per robot in order, how many cells its camera newly swept.
  std::vector<std::size_t> look(const std::vector<Vec2>& obstacles, const std::vector<Pose2D>& robots, double half_fov,
                                double range);

  /// Row-major indices (y * width + x) of the cells searched since the last call, in the order
  /// they were searched (incremental publishing).
  void take_new(std::vector<std::uint32_t>& cells);
  /// Row-major indices of every searched cell, ascending.
  void snapshot(std::vector<std::uint32_t>& cells) const;
  /// Marks the cell with row-major index `cell` searched (a subscriber rebuilding the layer);
  /// indices outside the grid are ignored.
  void mark_index(std::uint32_t cell);
  /// Bytes the two layers hold (allocated tiles and tile tables).
  std::size_t bytes() const { return obstacles_.bytes() + searched_.bytes(); }

 private:
  /// Marks cell (x, y) searched; true if it was not.
  bool set_searched(int x, int y);

  double width_, height_, cell_;
  std::uint32_t nx_, ny_;
  TiledGrid<std::uint8_t> obstacles_, searched_;
  std::size_t searched_count_ = 0;
  std::vector<std::uint32_t> new_;  ///< searched since the last take_new()
};

}  // namespace usar
