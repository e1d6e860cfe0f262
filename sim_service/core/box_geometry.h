#pragma once

#include <array>

#include "common/core/geometry.h"
#include "sim_service/core/world.h"

namespace usar::sim {

// Exact planar geometry of boxes (obstacles, walls, robot bodies), shared by the
// generator, the sensors, the difficulty measures, the renderer and the tests.

/// An axis-aligned bounding rectangle.
struct Aabb {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  bool overlaps(const Aabb& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool contains(const Vec2& p) const { return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1; }
  /// Euclidean distance (m) from `p` to the rectangle; 0 inside.
  double distance(const Vec2& p) const;
};

/// The four corners, counter-clockwise, world frame.
std::array<Vec2, 4> box_corners(const Box& b);
Aabb box_aabb(const Box& b);
/// The box a robot body occupies at `pose` (a square of side `size` m).
Box robot_box(const Pose2D& pose, double size);

/// True if `p` lies inside the box grown by `inflate` m on every side.
bool point_in_box(const Vec2& p, const Box& b, double inflate = 0.0);
/// Distance (m) from `p` to the box's boundary when outside; 0 inside.
double distance_to_box(const Vec2& p, const Box& b);

/// Penetration depth (m) of two boxes: the smallest translation along one of
/// their four edge normals that separates them (separating-axis theorem); 0 when
/// they are apart or only touch.
double box_penetration(const Box& a, const Box& b);

/// Shortest distance (m) between two boxes (0 when they touch or overlap), with
/// the closest points on `a` and on `b` when `pa` / `pb` are given.
double box_distance(const Box& a, const Box& b, Vec2* pa = nullptr, Vec2* pb = nullptr);

/// The point of the box (boundary or inside) nearest to `p`.
Vec2 closest_point_on_box(const Vec2& p, const Box& b);

/// Entry distance of the ray `origin + t * dir` (|dir| = 1) into the box, if the
/// ray starts outside it and enters within [0, max_t]; otherwise a negative value.
double ray_box_entry(const Vec2& origin, const Vec2& dir, const Box& b, double max_t);

}  // namespace usar::sim
