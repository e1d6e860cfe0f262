#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/tiled_grid.h"
#include "robot_controller/core/perception/obstacles.h"

namespace usar::controller {

/// The robot's own record of where it has searched: a coarse grid (cells of
/// explore.search_cell_m) whose cells are *searched* once they were inside the
/// camera's field of view within explore.search_range_m (the 3 m at which
/// victims can be told apart) with a clear line of sight, the laser beam
/// passing through them; and *blocked* once a laser return fell in them. It is
/// what "unexplored parts of the robot's map" means for move-to-goal: the
/// thesis's occupancy grid records only obstacles, not where the robot has looked.
class SearchMap {
 public:
  static constexpr std::uint8_t kSearched = 1;
  static constexpr std::uint8_t kBlocked = 2;
  static constexpr std::uint8_t kBlacklisted = 4;

  explicit SearchMap(GridGeometry geometry);

  /// Called in the control loop: marks what the robot sees from `pose` now.
  /// Beams within +-half_fov are followed up to min(their range, search_range);
  /// every return (any bearing) within search_range + one cell blocks its cell.
  void mark_view(const Pose2D& pose, const LaserScan& scan, const ObstaclesSchema& obstacles, double half_fov,
                 double search_range);
  /// Marks every cell within `radius` of `p` as never to be chosen as a goal.
  void blacklist(const Vec2& p, double radius);

  const GridGeometry& geometry() const { return geometry_; }
  std::uint8_t flags(std::uint32_t i) const { return flags_.get(column(i), row(i)); }
  /// The flags of cell (x, y) (column, row; inside the grid).
  std::uint8_t flags(int x, int y) const { return flags_.get(x, y); }
  /// Tiles of 64 x 64 cells allocated (the map is sparse: a tile the first time a cell in it is marked).
  std::size_t tile_count() const { return flags_.tile_count(); }
  /// Bytes held: the allocated tiles and the tile table.
  std::size_t bytes() const { return flags_.bytes(); }
  bool searched(const Vec2& p) const;
  bool blocked(const Vec2& p) const;
  /// An unsearched, unblocked, not blacklisted cell next to a searched one, with no blocked neighbour.
  bool frontier(std::uint32_t i) const;
  std::size_t searched_cells() const { return searched_; }

 private:
  std::int64_t index(double x, double y) const {
    const double fx = (x - geometry_.origin_x) * inv_cell_, fy = (y - geometry_.origin_y) * inv_cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return -1;
    return static_cast<std::int64_t>(fy) * geometry_.width + static_cast<std::int64_t>(fx);
  }
  /// Sets `f` on the cell containing world point (x, y); nothing outside the grid.
  void mark(double x, double y, std::uint8_t f) {
    const double fx = (x - geometry_.origin_x) * inv_cell_, fy = (y - geometry_.origin_y) * inv_cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return;
    auto& c = flags_.at(static_cast<int>(fx), static_cast<int>(fy));
    if (f == kSearched && !(c & kSearched)) ++searched_;
    c |= f;
  }
  int column(std::uint32_t i) const { return static_cast<int>(i % static_cast<std::uint32_t>(geometry_.width)); }
  int row(std::uint32_t i) const { return static_cast<int>(i / static_cast<std::uint32_t>(geometry_.width)); }
  void set(std::int64_t i, std::uint8_t f) {
    if (i < 0) return;
    const auto u = static_cast<std::uint32_t>(i);
    auto& c = flags_.at(column(u), row(u));
    if (f == kSearched && !(c & kSearched)) ++searched_;
    c |= f;
  }
  GridGeometry geometry_;
  double inv_cell_;
  TiledGrid<std::uint8_t> flags_;  ///< sparse: memory follows the area marked
  std::size_t searched_ = 0;
};

}  // namespace usar::controller
