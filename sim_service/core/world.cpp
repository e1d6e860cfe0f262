#include "sim_service/core/world.h"

#include <algorithm>
#include <cmath>

#include "sim_service/core/box_geometry.h"
#include "sim_service/core/point_grid.h"

namespace usar::sim {
namespace {

/// Covered area (m^2) of the union of `boxes` (indices into `all`) inside the
/// arena, on a raster of `cell` m.
double raster_area(const std::vector<Box>& all, const std::vector<std::size_t>& boxes, double width, double height,
                   double cell) {
  Aabb u = box_aabb(all[boxes[0]]);
  for (std::size_t i : boxes) {
    const Aabb a = box_aabb(all[i]);
    u = {std::min(u.x0, a.x0), std::min(u.y0, a.y0), std::max(u.x1, a.x1), std::max(u.y1, a.y1)};
  }
  u = {std::max(u.x0, 0.0), std::max(u.y0, 0.0), std::min(u.x1, width), std::min(u.y1, height)};
  if (u.x1 <= u.x0 || u.y1 <= u.y0) return 0.0;
  const int ix0 = static_cast<int>(std::floor(u.x0 / cell)), iy0 = static_cast<int>(std::floor(u.y0 / cell));
  const int ix1 = static_cast<int>(std::ceil(u.x1 / cell)), iy1 = static_cast<int>(std::ceil(u.y1 / cell));
  std::size_t n = 0;
  for (int iy = iy0; iy < iy1; ++iy)
    for (int ix = ix0; ix < ix1; ++ix) {
      const Vec2 c((ix + 0.5) * cell, (iy + 0.5) * cell);
      if (c.x() > width || c.y() > height) continue;
      for (std::size_t i : boxes)
        if (point_in_box(c, all[i])) {
          ++n;
          break;
        }
    }
  return static_cast<double>(n) * cell * cell;
}

}  // namespace

double World::obstacle_coverage() const {
  if (width <= 0 || height <= 0) return 0.0;
  // Boxes that overlap no other box and lie inside the arena count exactly;
  // groups of overlapping boxes (and boxes crossing the arena's edge) are
  // rasterised at 1 cm so overlaps count once.
  std::vector<Vec2> centres;
  double reach = 0.0;
  for (const Box& b : obstacles) {
    centres.emplace_back(b.x, b.y);
    reach = std::max(reach, std::hypot(b.width, b.height));
  }
  PointGrid grid;
  grid.build(centres, std::max(reach, 0.5));
  std::vector<int> group(obstacles.size(), -1);
  std::vector<std::vector<std::size_t>> groups;
  double area = 0.0;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (group[i] >= 0) continue;
    // Flood the overlap graph from i.
    std::vector<std::size_t> members{i}, todo{i};
    group[i] = static_cast<int>(groups.size());
    while (!todo.empty()) {
      const std::size_t k = todo.back();
      todo.pop_back();
      grid.near(centres[k], reach, [&](std::size_t j) {
        if (group[j] >= 0 || box_penetration(obstacles[k], obstacles[j]) <= 1e-9) return;
        group[j] = group[i];
        members.push_back(j);
        todo.push_back(j);
      });
    }
    const Aabb a = box_aabb(obstacles[i]);
    if (members.size() == 1 && a.x0 >= 0 && a.y0 >= 0 && a.x1 <= width && a.y1 <= height)
      area += obstacles[i].width * obstacles[i].height;
    else
      area += raster_area(obstacles, members, width, height, 0.01);
    groups.push_back(std::move(members));
  }
  return area / (width * height);
}

std::vector<Box> arena_walls(const World& w, double t) {
  return {
      {w.width / 2, -t / 2, w.width + 2 * t, t, 0.0},
      {w.width / 2, w.height + t / 2, w.width + 2 * t, t, 0.0},
      {-t / 2, w.height / 2, t, w.height, 0.0},
      {w.width + t / 2, w.height / 2, t, w.height, 0.0},
  };
}

}  // namespace usar::sim
