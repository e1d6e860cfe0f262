#pragma once

#include <memory>
#include <vector>

#include "common/core/geometry.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

class btCollisionWorld;

namespace usar::sim {

/// Rigid-body physics of the arena in Bullet: walls and obstacles are static
/// boxes, robots are planar dynamic boxes (x, y, yaw only) driven by setting
/// their body velocity from the commanded (linear, angular) at every substep.
/// Bullet's contact solver alone decides whether they move: a robot pushing
/// into a gap narrower than itself stays wedged, nothing teleports it out.
class Physics {
 public:
  Physics(const World& world, const RobotBodyConfig& body);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  std::size_t robot_count() const;

  /// Sets the velocity robot `i` tries to drive at (m/s, rad/s, robot frame).
  void set_drive(std::size_t i, double linear, double angular);

  /// Advances time by `dt` seconds in `substeps` equal Bullet steps.
  void step(double dt, int substeps);

  Pose2D pose(std::size_t i) const;
  /// Measured body velocity: forward speed (m/s) and yaw rate (rad/s).
  double linear_velocity(std::size_t i) const;
  double angular_velocity(std::size_t i) const;
  /// True if robot i touches an obstacle, a wall or another robot.
  bool in_contact(std::size_t i) const;

  /// Bullet's collision world (for ray tests). Robots use collision group 2, static geometry group 1.
  btCollisionWorld* collision_world() const;
  /// Index of the robot owning a Bullet collision object, or -1 for static geometry.
  int robot_of(const void* collision_object) const;

  static constexpr int kStaticGroup = 1;
  static constexpr int kRobotGroup = 2;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::sim
