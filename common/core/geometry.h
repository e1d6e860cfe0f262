#pragma once

#include <cmath>

#include <Eigen/Core>

namespace usar {

/// A point or displacement in metres (world or robot frame, as documented at each use).
using Vec2 = Eigen::Vector2d;

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle in radians to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

inline double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// A planar pose: position in metres (world frame) and heading in radians,
/// counter-clockwise from +x.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }

  /// Maps a point given in this pose's frame (x ahead, y left) to the world frame.
  Vec2 to_world(const Vec2& local) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * local.x() - s * local.y(), y + s * local.x() + c * local.y()};
  }

  /// Maps a world point into this pose's frame (x ahead, y left).
  Vec2 to_local(const Vec2& world) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = world.x() - x, dy = world.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }

  /// Bearing (rad, + = left, in (-pi, pi]) of a world point seen from this pose.
  double bearing_to(const Vec2& world) const {
    return wrap_angle(std::atan2(world.y() - y, world.x() - x) - theta);
  }

  double distance_to(const Vec2& world) const { return (world - position()).norm(); }
};

inline bool is_finite(double v) { return std::isfinite(v); }
inline bool is_finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

}  // namespace usar
