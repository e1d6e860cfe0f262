#pragma once

// A small kinematic world for closed-loop tests of the controller core, with no
// DDS and no physics engine: axis-aligned boxes (walls, obstacles), point
// victims, a unicycle robot with acceleration limits, and a simple ray caster
// for the laser, the blob camera and the fiducial finder. The controller
// under test only ever sees the Perception it produces.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/core/perception.h"

namespace usar::toy {

struct Box {
  double x0, y0, x1, y1;  ///< axis-aligned, x0 < x1, y0 < y1
};

struct Victim {
  Vec2 p;
  bool real = true;
  std::uint32_t fiducial = 0;
};

struct SensorSpec {
  int beams = 361;
  double fov = kPi;           ///< laser field of view
  double range = 8.0;
  double camera_fov = kPi / 2;
  double camera_range = 8.0;
  double identify_range = 3.0;  ///< true colours within this range (as the sim)
  double fiducial_range = 2.0;
};

/// Distance along the ray from `o` in direction `d` (unit) to the box, or +inf.
inline double ray_box(const Vec2& o, const Vec2& d, const Box& b) {
  double tmin = 0.0, tmax = std::numeric_limits<double>::infinity();
  const double lo[2] = {b.x0, b.y0}, hi[2] = {b.x1, b.y1};
  for (int k = 0; k < 2; ++k) {
    const double ok = o[k], dk = d[k];
    if (std::abs(dk) < 1e-12) {
      if (ok < lo[k] || ok > hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double t1 = (lo[k] - ok) / dk, t2 = (hi[k] - ok) / dk;
    if (t1 > t2) std::swap(t1, t2);
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
    if (tmin > tmax) return std::numeric_limits<double>::infinity();
  }
  return tmin;
}

class World {
 public:
  /// A closed room [0, w] x [0, h] (walls 0.2 m thick outside it).
  World(double w, double h) : w_(w), h_(h) {
    boxes_.push_back({-0.2, -0.2, w + 0.2, 0.0});
    boxes_.push_back({-0.2, h, w + 0.2, h + 0.2});
    boxes_.push_back({-0.2, 0.0, 0.0, h});
    boxes_.push_back({w, 0.0, w + 0.2, h});
  }
  void add_box(const Box& b) { boxes_.push_back(b); }
  void add_victim(const Victim& v) { victims_.push_back(v); }
  const std::vector<Box>& boxes() const { return boxes_; }
  double width() const { return w_; }
  double height() const { return h_; }

  double cast(const Vec2& o, double angle, double max_range) const {
    const Vec2 d(std::cos(angle), std::sin(angle));
    double best = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes_) best = std::min(best, ray_box(o, d, b));
    return best <= max_range ? best : std::numeric_limits<double>::infinity();
  }
  bool line_of_sight(const Vec2& a, const Vec2& b) const {
    const Vec2 d = b - a;
    const double len = d.norm();
    if (len < 1e-9) return true;
    return cast(a, std::atan2(d.y(), d.x()), len) >= len;
  }

  /// Everything the robot at `pose` perceives at tick `tick` (sim time tick * 0.1 s).
  void perceive(const Pose2D& pose, Tick tick, Perception& out, const SensorSpec& s = {}) const {
    out.tick = tick;
    out.stamp = SimTime::from_ms(static_cast<std::int64_t>(tick) * 100);
    out.pose = pose;
    out.laser.angle_min = -s.fov / 2;
    out.laser.angle_increment = s.beams > 1 ? s.fov / (s.beams - 1) : 0.0;
    out.laser.range_min = 0.0;
    out.laser.range_max = s.range;
    out.laser.ranges.resize(static_cast<std::size_t>(s.beams));
    for (int i = 0; i < s.beams; ++i)
      out.laser.ranges[static_cast<std::size_t>(i)] =
          static_cast<float>(cast(pose.position(), pose.theta + out.laser.bearing(static_cast<std::size_t>(i)), s.range));
    out.blobs.clear();
    out.fiducials.clear();
    for (const Victim& v : victims_) {
      const double d = pose.distance_to(v.p);
      const double b = pose.bearing_to(v.p);
      if (!line_of_sight(pose.position(), v.p)) continue;
      if (d <= s.camera_range && std::abs(b) <= s.camera_fov / 2) {
        Blob blob;
        blob.colour = d > s.identify_range ? BlobColour::kAmbiguous : (v.real ? BlobColour::kGreen : BlobColour::kBlue);
        blob.bearing = b;
        blob.range = d;
        blob.angular_width = blob.angular_height = 2 * std::atan2(0.15, d);
        out.blobs.push_back(blob);
      }
      if (d <= s.fiducial_range && std::abs(b) <= kPi / 2) out.fiducials.push_back({v.fiducial, b, d});
    }
  }

  /// Whether a square robot of side `size` at `pose` overlaps any box (separating axes).
  bool touches(const Pose2D& pose, double size) const {
    const double h = size / 2, c = std::cos(pose.theta), s = std::sin(pose.theta);
    const Vec2 corners[4] = {pose.to_world({h, h}), pose.to_world({-h, h}), pose.to_world({-h, -h}),
                             pose.to_world({h, -h})};
    for (const Box& b : boxes_) {
      double minx = 1e18, maxx = -1e18, miny = 1e18, maxy = -1e18;
      for (const Vec2& p : corners) {
        minx = std::min(minx, p.x());
        maxx = std::max(maxx, p.x());
        miny = std::min(miny, p.y());
        maxy = std::max(maxy, p.y());
      }
      if (maxx <= b.x0 || minx >= b.x1 || maxy <= b.y0 || miny >= b.y1) continue;  // box axes separate
      bool separated = false;
      for (const Vec2& axis : {Vec2(c, s), Vec2(-s, c)}) {
        const double centre = axis.dot(pose.position());
        double lo = 1e18, hi = -1e18;
        for (const Vec2& q : {Vec2(b.x0, b.y0), Vec2(b.x1, b.y0), Vec2(b.x1, b.y1), Vec2(b.x0, b.y1)}) {
          lo = std::min(lo, axis.dot(q));
          hi = std::max(hi, axis.dot(q));
        }
        if (hi <= centre - h || lo >= centre + h) separated = true;
      }
      if (!separated) return true;
    }
    return false;
  }

  /// The smallest distance from the robot's centre to any box.
  double centre_clearance(const Vec2& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes_) {
      const double dx = std::max({b.x0 - p.x(), 0.0, p.x() - b.x1});
      const double dy = std::max({b.y0 - p.y(), 0.0, p.y() - b.y1});
      best = std::min(best, std::hypot(dx, dy));
    }
    return best;
  }

 private:
  double w_, h_;
  std::vector<Box> boxes_;
  std::vector<Victim> victims_;
};

/// A unicycle that follows (linear, angular) commands within acceleration limits (as the sim's robot body).
struct Plant {
  Pose2D pose;
  Velocity v;
  double max_linear = 0.5, max_angular = 1.75, max_linear_accel = 1.0, max_angular_accel = 4.0;

  void step(const Velocity& cmd, double dt) {
    auto approach = [](double cur, double target, double max_delta) {
      return cur + std::clamp(target - cur, -max_delta, max_delta);
    };
    const double lin = std::clamp(cmd.linear, -max_linear, max_linear);
    const double ang = std::clamp(cmd.angular, -max_angular, max_angular);
    v.linear = approach(v.linear, lin, max_linear_accel * dt);
    v.angular = approach(v.angular, ang, max_angular_accel * dt);
    // Integrate in small substeps.
    const int n = 10;
    for (int k = 0; k < n; ++k) {
      pose.x += v.linear * std::cos(pose.theta) * dt / n;
      pose.y += v.linear * std::sin(pose.theta) * dt / n;
      pose.theta = wrap_angle(pose.theta + v.angular * dt / n);
    }
  }
};

}  // namespace usar::toy
