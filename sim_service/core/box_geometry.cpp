#include "sim_service/core/box_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usar::sim {

double Aabb::distance(const Vec2& p) const {
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
  const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  return std::hypot(dx, dy);
}

std::array<Vec2, 4> box_corners(const Box& b) {
  const double c = std::cos(b.theta), s = std::sin(b.theta);
  const double hx = b.width / 2, hy = b.height / 2;
  const Vec2 ex(c * hx, s * hx), ey(-s * hy, c * hy);
  const Vec2 o(b.x, b.y);
  return {o - ex - ey, o + ex - ey, o + ex + ey, o - ex + ey};
}

Aabb box_aabb(const Box& b) {
  const double c = std::abs(std::cos(b.theta)), s = std::abs(std::sin(b.theta));
  const double ex = 0.5 * (c * b.width + s * b.height), ey = 0.5 * (s * b.width + c * b.height);
  return {b.x - ex, b.y - ey, b.x + ex, b.y + ey};
}

Box robot_box(const Pose2D& pose, double size) { return {pose.x, pose.y, size, size, pose.theta}; }

namespace {

Vec2 to_local(const Vec2& p, const Box& b) {
  const double c = std::cos(b.theta), s = std::sin(b.theta);
  const double dx = p.x() - b.x, dy = p.y() - b.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace

bool point_in_box(const Vec2& p, const Box& b, double inflate) {
  const Vec2 l = to_local(p, b);
  return std::abs(l.x()) <= b.width / 2 + inflate && std::abs(l.y()) <= b.height / 2 + inflate;
}

double distance_to_box(const Vec2& p, const Box& b) {
  const Vec2 l = to_local(p, b);
  const double dx = std::max(std::abs(l.x()) - b.width / 2, 0.0);
  const double dy = std::max(std::abs(l.y()) - b.height / 2, 0.0);
  return std::hypot(dx, dy);
}

Vec2 closest_point_on_box(const Vec2& p, const Box& b) {
  const Vec2 l = to_local(p, b);
  const double lx = std::clamp(l.x(), -b.width / 2, b.width / 2), ly = std::clamp(l.y(), -b.height / 2, b.height / 2);
  const double c = std::cos(b.theta), s = std::sin(b.theta);
  return {b.x + c * lx - s * ly, b.y + s * lx + c * ly};
}

double box_distance(const Box& a, const Box& b, Vec2* pa, Vec2* pb) {
  if (box_penetration(a, b) > 0.0) {
    if (pa) *pa = Vec2(a.x, a.y);
    if (pb) *pb = Vec2(a.x, a.y);
    return 0.0;
  }
  // Two separated convex polygons are closest at a vertex of one of them.
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& v : box_corners(a)) {
    const Vec2 q = closest_point_on_box(v, b);
    const double d = (q - v).norm();
    if (d < best) {
      best = d;
      if (pa) *pa = v;
      if (pb) *pb = q;
    }
  }
  for (const Vec2& v : box_corners(b)) {
    const Vec2 q = closest_point_on_box(v, a);
    const double d = (q - v).norm();
    if (d < best) {
      best = d;
      if (pa) *pa = q;
      if (pb) *pb = v;
    }
  }
  return best;
}

double box_penetration(const Box& a, const Box& b) {
  const auto ca = box_corners(a), cb = box_corners(b);
  double depth = std::numeric_limits<double>::infinity();
  for (const Box* box : {&a, &b}) {
    const double c = std::cos(box->theta), s = std::sin(box->theta);
    for (const Vec2& axis : {Vec2(c, s), Vec2(-s, c)}) {
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const Vec2& p : ca) {
        const double v = p.dot(axis);
        amin = std::min(amin, v);
        amax = std::max(amax, v);
      }
      for (const Vec2& p : cb) {
        const double v = p.dot(axis);
        bmin = std::min(bmin, v);
        bmax = std::max(bmax, v);
      }
      const double overlap = std::min(amax, bmax) - std::max(amin, bmin);
      if (overlap <= 0.0) return 0.0;
      depth = std::min(depth, overlap);
    }
  }
  return depth;
}

double ray_box_entry(const Vec2& origin, const Vec2& dir, const Box& b, double max_t) {
  const Vec2 o = to_local(origin, b);
  const double c = std::cos(b.theta), s = std::sin(b.theta);
  const Vec2 d(c * dir.x() + s * dir.y(), -s * dir.x() + c * dir.y());
  const double h[2] = {b.width / 2, b.height / 2};
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return -1.0;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (-h[k] - o[k]) * inv, tb = (h[k] - o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t0 < 0.0 || t0 > max_t) return -1.0;
  return t0;
}

}  // namespace usar::sim
