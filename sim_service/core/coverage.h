#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/core/geometry.h"
#include "sim_service/core/world.h"

namespace usar::sim {

class GridRays;

/// Environment coverage from ground truth (a metric: trials and tests only).
///
/// Definition (docs/trials.md): the fraction of the arena's *free* area (cells
/// whose centre is not inside an obstacle) that has been inside some robot's
/// camera view within the identification range (3 m) with an unobstructed line
/// of sight from the robot's centre. Evaluated on a square grid; a cell counts
/// once it has been seen at least once.
class CoverageTracker {
 public:
  struct Params {
    double cell_m = 0.1;           ///< grid resolution
    double range_m = 3.0;          ///< identification range
    double fov_rad = 1.5707963267948966;  ///< camera field of view (90 deg)
  };
  CoverageTracker(const World& world, Params p);
  ~CoverageTracker();
  CoverageTracker(const CoverageTracker& other);
  CoverageTracker(CoverageTracker&&) noexcept;
  CoverageTracker& operator=(const CoverageTracker&) = delete;
  CoverageTracker& operator=(CoverageTracker&&) = delete;

  /// Marks what a robot at `pose` sees now.
  void observe(const Pose2D& pose);

  /// Covered free cells / free cells, in [0, 1].
  double coverage() const;
  std::size_t free_cells() const { return free_cells_; }
  const Params& params() const { return p_; }
  std::size_t covered_cells() const { return covered_count_; }
  /// Whether the cell containing `p` has been seen (false outside the arena or inside obstacles).
  bool covered(const Vec2& p) const;

 private:
  const World& world_;
  Params p_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> state_;  ///< 0 free unseen, 1 free seen, 2 obstacle
  std::size_t free_cells_ = 0;
  std::size_t covered_count_ = 0;
  std::unique_ptr<GridRays> rays_;  ///< exact segment tests against the obstacles, on a grid
};

/// True if the segment a-b crosses the (possibly rotated) box.
bool segment_hits_box(const Vec2& a, const Vec2& b, const Box& box);

}  // namespace usar::sim
