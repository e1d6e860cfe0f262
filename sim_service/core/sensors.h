#pragma once

#include <vector>

#include "common/core/perception.h"
#include "common/core/rng.h"
#include "sim_service/core/physics.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// The robots' sensors, computed from the world and the physics state.
class Sensors {
 public:
  Sensors(const World& world, const SimConfig& cfg, bool camera_occluded_by_obstacles);

  /// Laser ranges of robot `i` (Bullet ray tests against walls, obstacles and
  /// other robots; victims are not in the physics world, so the laser never sees them).
  void laser(const Physics& physics, std::size_t i, LaserScan& out, Rng& noise) const;

  /// Camera blobs of robot `i`: victims (true colour only within the
  /// identification range) and other robots (red).
  void camera(const Physics& physics, std::size_t i, std::vector<Blob>& out) const;

  /// Fiducials (victim beacons) in range, field of view and line of sight.
  void fiducials(const Physics& physics, std::size_t i, std::vector<FiducialReading>& out) const;

 private:
  /// True if the segment a-b is free of static geometry (walls and obstacles).
  bool line_of_sight(const Physics& physics, const Vec2& a, const Vec2& b) const;

  const World& world_;
  SimConfig cfg_;
  bool occluded_;
};

}  // namespace usar::sim
