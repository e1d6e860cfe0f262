#include "common/core/searched_area.h"

#include <algorithm>
#include <cmath>

#include "common/core/cone_cull.h"

namespace usar {

SearchedArea::SearchedArea(double w, double h, double cell)
    : width_(w),
      height_(h),
      cell_(cell),
      nx_(static_cast<std::uint32_t>(std::ceil(w / cell))),
      ny_(static_cast<std::uint32_t>(std::ceil(h / cell))),
      obstacles_(static_cast<int>(nx_), static_cast<int>(ny_), 0),
      searched_(static_cast<int>(nx_), static_cast<int>(ny_), 0) {}

std::pair<int, int> SearchedArea::cell_of(const Vec2& p) const {
  const int x = std::clamp(static_cast<int>(std::floor(p.x() / cell_)), 0, static_cast<int>(nx_) - 1);
  const int y = std::clamp(static_cast<int>(std::floor(p.y() / cell_)), 0, static_cast<int>(ny_) - 1);
  return {x, y};
}

void SearchedArea::clear_obstacles() { obstacles_.clear(); }

void SearchedArea::mark_obstacle(const Vec2& p) {
  if (p.x() < 0 || p.y() < 0 || p.x() >= width_ || p.y() >= height_) return;
  const auto [x, y] = cell_of(p);
  obstacles_.at(x, y) = 1;
}

void SearchedArea::clear_obstacles_near(const Vec2& p, double radius) {
  const int r = static_cast<int>(std::ceil(radius / cell_));
  const auto [cx, cy] = cell_of(p);
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x)
      if (inside(x, y) && (centre(x, y) - p).norm() <= radius)
        if (std::uint8_t* c = obstacles_.find(x, y)) *c = 0;  // a tile never written holds no obstacle
}

bool SearchedArea::set_searched(int x, int y) {
  if (searched_.get(x, y) != 0) return false;
  searched_.at(x, y) = 1;
  ++searched_count_;
  new_.push_back(static_cast<std::uint32_t>(y) * nx_ + static_cast<std::uint32_t>(x));
  return true;
}

void SearchedArea::mark_searched(const Vec2& p, double radius) {
  const int r = static_cast<int>(std::ceil(radius / cell_));
  const auto [cx, cy] = cell_of(p);
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x)
      if (inside(x, y) && (centre(x, y) - p).norm() <= radius) set_searched(x, y);
}

std::size_t SearchedArea::mark_view(const Pose2D& pose, double half_fov, double range) {
  const Vec2 o = pose.position();
  const int r = static_cast<int>(std::ceil(range / cell_));
  const auto [cx, cy] = cell_of(o);
  const ConeCull cone(pose, half_fov);
  std::size_t fresh = 0;
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x) {
      // A cell searched before stays searched: only the others need the wedge and the line of sight.
      if (!inside(x, y) || searched(x, y)) continue;
      const Vec2 c = centre(x, y);
      const double d = (c - o).norm();
      if (d > range) continue;
      if (d > 0.5 * cell_ && (cone.surely_outside(c - o, d) ||
                              std::fabs(wrap_angle(std::atan2(c.y() - o.y(), c.x() - o.x()) - pose.theta)) > half_fov))
        continue;
      // Line of sight: march from the camera to the cell at half-cell steps; a
      // known obstacle cell on the way (other than the target) hides it.
      bool visible = true;
      const int steps = static_cast<int>(std::ceil(d / (0.5 * cell_)));
      for (int k = 1; k < steps && visible; ++k) {
        const auto [ix, iy] = cell_of(o + (c - o) * (static_cast<double>(k) / steps));
        if ((ix != x || iy != y) && obstacle(ix, iy)) visible = false;
      }
      if (visible && set_searched(x, y)) ++fresh;
    }
  return fresh;
}

std::size_t SearchedArea::searched_obstacle_cells() const {
  std::size_t n = 0;
  searched_.for_each_row_major([&](int x, int y, std::uint8_t s) {
    if (s != 0 && obstacle(x, y)) ++n;
  });
  return n;
}

std::vector<std::size_t> SearchedArea::look(const std::vector<Vec2>& obstacles, const std::vector<Pose2D>& robots,
                                            double half_fov, double range) {
  clear_obstacles();
  for (const Vec2& o : obstacles) mark_obstacle(o);
  for (const Pose2D& r : robots) clear_obstacles_near(r.position(), kSearchedBodyRadiusM);
  std::vector<std::size_t> fresh;
  fresh.reserve(robots.size());
  for (const Pose2D& r : robots) {
    mark_searched(r.position(), kSearchedTrailRadiusM);
    fresh.push_back(mark_view(r, half_fov, range));
  }
  return fresh;
}

void SearchedArea::take_new(std::vector<std::uint32_t>& cells) {
  cells.clear();
  cells.swap(new_);
}

void SearchedArea::snapshot(std::vector<std::uint32_t>& cells) const {
  cells.clear();
  cells.reserve(searched_count_);
  searched_.for_each_row_major([&](int x, int y, std::uint8_t s) {
    if (s != 0) cells.push_back(static_cast<std::uint32_t>(y) * nx_ + static_cast<std::uint32_t>(x));
  });
}

void SearchedArea::mark_index(std::uint32_t cell) {
  if (cell >= nx_ * ny_) return;
  set_searched(static_cast<int>(cell % nx_), static_cast<int>(cell / nx_));
}

}  // namespace usar
