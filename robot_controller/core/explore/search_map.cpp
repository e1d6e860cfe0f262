#include "robot_controller/core/explore/search_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace usar::controller {

SearchMap::SearchMap(GridGeometry geometry) : geometry_(geometry), inv_cell_(1.0 / geometry.resolution) {
  if (!geometry_.valid()) throw std::invalid_argument("search map: invalid geometry");
  flags_ = TiledGrid<std::uint8_t>(geometry_.width, geometry_.height, 0);
}

void SearchMap::mark_view(const Pose2D& pose, const LaserScan& scan, const ObstaclesSchema& obstacles,
                          double half_fov, double search_range) {
  const double cell = geometry_.resolution;
  set(geometry_.index_of(pose.position()), kSearched);
  // Follow enough beams that neighbouring rays are at most 0.8 cells apart at
  // search_range, stepping one cell at a time along each (the beams' unit
  // vectors come from the obstacles schema's cache: no trigonometry here).
  const std::size_t n = scan.ranges.size();
  std::size_t stride = 1;
  if (scan.angle_increment > 0.0 && search_range > 0.0)
    stride = std::max<std::size_t>(1, static_cast<std::size_t>((0.8 * cell / search_range) / scan.angle_increment));
  const double c0 = std::cos(pose.theta), s0 = std::sin(pose.theta);
  for (std::size_t i = 0; i < n; i += stride) {
    if (std::abs(scan.bearing(i)) > half_fov) continue;
    const double r = scan.ranges[i];
    if (std::isnan(r)) continue;
    const double free = std::min(r, search_range);
    const double cb = obstacles.beam_cos(i), sb = obstacles.beam_sin(i);
    const double dx = c0 * cb - s0 * sb, dy = s0 * cb + c0 * sb;  // world direction of the beam
    for (double t = cell; t <= free; t += cell) mark(pose.x + t * dx, pose.y + t * dy, kSearched);
  }
  // Blocked cells: every return within reach, thinned like the beams above
  // (neighbouring returns 0.5 deg apart mostly fall in the same 25 cm cell).
  std::int64_t last = -1;
  const auto& returns = obstacles.returns();
  for (std::size_t k = 0; k < returns.size(); k += stride) {
    const ObstacleReturn& ret = returns[k];
    if (ret.range > search_range + cell) continue;
    const double x = ret.x(), y = ret.y();
    const std::int64_t i = index(pose.x + c0 * x - s0 * y, pose.y + s0 * x + c0 * y);
    if (i == last) continue;  // neighbouring beams mostly end in the same cell
    last = i;
    set(i, kBlocked);
  }
}

void SearchMap::blacklist(const Vec2& p, double radius) {
  const double cell = geometry_.resolution;
  for (double dy = -radius; dy <= radius + 1e-9; dy += cell)
    for (double dx = -radius; dx <= radius + 1e-9; dx += cell)
      if (dx * dx + dy * dy <= radius * radius + 1e-9) {
        const std::int64_t i = geometry_.index_of({p.x() + dx, p.y() + dy});
        if (i >= 0) set(i, kBlacklisted);
      }
}

bool SearchMap::searched(const Vec2& p) const {
  const std::int64_t i = geometry_.index_of(p);
  return i >= 0 && (flags(static_cast<std::uint32_t>(i)) & kSearched);
}

bool SearchMap::blocked(const Vec2& p) const {
  const std::int64_t i = geometry_.index_of(p);
  return i < 0 || (flags(static_cast<std::uint32_t>(i)) & kBlocked);
}

bool SearchMap::frontier(std::uint32_t i) const {
  const int w = geometry_.width, h = geometry_.height;
  const int x = column(i), y = row(i);
  if (flags_.get(x, y) != 0) return false;  // searched, blocked or blacklisted
  if (x == 0 || y == 0 || x == w - 1 || y == h - 1) return false;  // the border is outside the arena
  bool next_to_searched = false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const std::uint8_t f = flags_.get(x + dx, y + dy);
      if (f & kBlocked) return false;
      if ((dx == 0 || dy == 0) && (f & kSearched)) next_to_searched = true;
    }
  return next_to_searched;
}

}  // namespace usar::controller
