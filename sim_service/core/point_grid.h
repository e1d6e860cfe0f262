#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/core/geometry.h"

namespace usar::sim {

/// A uniform grid of points (robots, victims) for radius queries: rebuilt in
/// O(n) by a counting sort, queried by visiting the cells a disc overlaps.
/// Reuses its storage, so rebuilding every tick does not allocate once grown.
class PointGrid {
 public:
  /// Indexes `points` in cells of `cell` metres. Points may lie anywhere.
  void build(const std::vector<Vec2>& points, double cell) {
    cell_ = cell;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    if (!points.empty()) {
      x0 = x1 = points[0].x();
      y0 = y1 = points[0].y();
      for (const Vec2& p : points) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
    }
    x0_ = x0;
    y0_ = y0;
    nx_ = static_cast<int>((x1 - x0) / cell) + 1;
    ny_ = static_cast<int>((y1 - y0) / cell) + 1;
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    cell_of_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of_[i] = index(points[i]);
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(points.size());
    fill_ = start_;
    for (std::size_t i = 0; i < points.size(); ++i) items_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  /// Calls f(i) for every point whose cell overlaps the disc (a superset of the
  /// points within `radius` of `c`: callers check the exact distance).
  template <class F>
  void near(const Vec2& c, double radius, F&& f) const {
    if (items_.empty()) return;
    const int ix0 = std::max(0, static_cast<int>(std::floor((c.x() - radius - x0_) / cell_)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((c.y() - radius - y0_) / cell_)));
    const int ix1 = std::min(nx_ - 1, static_cast<int>(std::floor((c.x() + radius - x0_) / cell_)));
    const int iy1 = std::min(ny_ - 1, static_cast<int>(std::floor((c.y() + radius - y0_) / cell_)));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t cidx = static_cast<std::size_t>(iy) * nx_ + ix;
        for (std::uint32_t k = start_[cidx]; k < start_[cidx + 1]; ++k) f(static_cast<std::size_t>(items_[k]));
      }
  }

 private:
  std::size_t index(const Vec2& p) const {
    const int ix = std::clamp(static_cast<int>((p.x() - x0_) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>((p.y() - y0_) / cell_), 0, ny_ - 1);
    return static_cast<std::size_t>(iy) * nx_ + ix;
  }

  double cell_ = 1.0, x0_ = 0.0, y0_ = 0.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, fill_, items_;
  std::vector<std::size_t> cell_of_;
};

}  // namespace usar::sim
