#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/geometry.h"

namespace usar::sim {

/// An obstacle: a box on the floor, seen by the laser, not by the camera.
struct Box {
  double x = 0.0;       ///< m, centre
  double y = 0.0;
  double width = 0.5;   ///< m along the box's own x axis
  double height = 0.5;  ///< m along its own y axis
  double theta = 0.0;   ///< rad
};

/// A passage through a void's wall, from a to b (world frame).
struct Opening {
  Vec2 a;
  Vec2 b;
};

/// An open area walled by obstacles (thesis 5.3.2). (x, y) is the lower-left corner.
struct Void {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;
  std::vector<Opening> openings;
};

/// A victim: seen by the camera, not by the laser; carries a fiducial beacon.
struct Victim {
  std::uint32_t id = 0;
  std::uint32_t fiducial_id = 0;
  Vec2 position{0.0, 0.0};
  bool real = true;  ///< false: a negative victim (looks like a victim beyond 3 m)
};

struct RobotStart {
  std::string id;
  Pose2D pose;
};

/// A complete USAR world: what world files hold and the generator produces.
/// The arena spans [0, width] x [0, height] and is closed by walls.
struct World {
  std::string name = "world";
  std::uint32_t seed = 0;
  double width = 20.0;
  double height = 20.0;
  std::vector<Box> obstacles;
  std::vector<Void> voids;
  std::vector<Victim> victims;
  std::vector<RobotStart> robots;

  /// Fraction of the arena covered by obstacles: exact for boxes that overlap no
  /// other box; overlapping groups are rasterised at 1 cm so overlaps count once.
  double obstacle_coverage() const;
};

/// The four outer walls as boxes of thickness `t` outside the arena.
std::vector<Box> arena_walls(const World& w, double t = 0.2);

/// Side of a victim's box (m): what the camera sees of it.
inline constexpr double kVictimSize = 0.3;

}  // namespace usar::sim
