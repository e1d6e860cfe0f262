#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// A laser's beams, relative to the sensor's heading: beam k points at
/// heading + angle_min + k * increment and reaches `range` metres.
struct BeamPattern {
  double angle_min = 0.0;  ///< rad
  double increment = 0.0;  ///< rad
  int count = 0;
  double range = 0.0;      ///< m
};

/// Ray queries against what the laser sees: static boxes (arena walls and
/// obstacles) and robot bodies (squares). Victims are never part of it.
///
/// Two implementations give the same answers (sim_service/tests/sensors_test.cpp checks it beam
/// for beam): BulletRays (Bullet's rayTest, the reference) and GridRays (a
/// uniform grid over the static boxes with exact slab tests, many times faster).
/// Not thread-safe: queries reuse internal scratch space.
class RayCaster {
 public:
  virtual ~RayCaster() = default;

  /// Robot bodies for the next queries (true poses; call once per tick, after physics).
  virtual void set_robots(const std::vector<Pose2D>& poses) = 0;

  /// Fills out[0 .. beams.count) with the distance (m) to the first static box or
  /// robot along each beam from `sensor`, +infinity when nothing is within range.
  /// Robot `self` (an index into set_robots' poses, or -1) is ignored.
  virtual void scan(const Pose2D& sensor, const BeamPattern& beams, int self, float* out) = 0;

  /// True if the segment a-b crosses no static box (robots do not block it).
  virtual bool line_of_sight(const Vec2& a, const Vec2& b) = 0;

  virtual const char* name() const = 0;
};

/// Builds a ray caster over `statics` (walls and obstacles) for robots of side `robot_size` m.
std::unique_ptr<RayCaster> make_ray_caster(RayBackend backend, const std::vector<Box>& statics, double robot_size);

/// The static geometry of a world as the sensors and physics see it: arena walls, then obstacles.
std::vector<Box> static_boxes(const World& w);

}  // namespace usar::sim
