#pragma once

#include <memory>
#include <vector>

#include "common/core/geometry.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// Rigid-body physics of the arena in Bullet: walls and obstacles are static
/// boxes, robots are planar dynamic boxes (x, y, yaw only) driven by setting
/// their body velocity from the commanded (linear, angular) at every substep,
/// along their current heading (differential drive: no sideways motion of its
/// own). Bullet's contact solver alone decides whether they move: a robot
/// pushing into a gap narrower than itself stays wedged, nothing teleports it
/// out. Deterministic: the same inputs give the same trajectories.
///
/// With ContactModel::kStall (Player/Stage's position model) robots are not
/// Bullet bodies: each substep every robot's pose is integrated kinematically
/// from its drive, and a robot whose new footprint would overlap a static box
/// or another robot's footprint (now, or where that robot moves this substep)
/// keeps its pose for that substep: it stalls, with zero measured velocity,
/// until a drive that leads to a free pose (reversing, or a turn that is free
/// itself). It never slides along what it touches and never overlaps anything.
/// Exact oriented-box overlap (box_geometry); candidates from Bullet's
/// broadphase (statics) and a PointGrid (robots). Deterministic and
/// independent of the robots' order.
class Physics {
 public:
  /// `statics`: the boxes that never move (static_boxes(world)).
  Physics(const std::vector<Box>& statics, const std::vector<RobotStart>& robots, const RobotBodyConfig& body,
          ContactModel contact = ContactModel::kBullet);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  std::size_t robot_count() const;

  /// Sets the velocity robot `i` tries to drive at (m/s forward, rad/s counter-clockwise).
  void set_drive(std::size_t i, double linear, double angular);

  /// Advances time by `dt` seconds in `substeps` equal Bullet (or, kStall, kinematic) steps. Contacts are
  /// found once bodies overlap (Bullet's box-box detector), so a body can sink
  /// into another by about what its fastest point travels in one substep before
  /// the solver pushes it back: about 1 cm for a robot at 10 substeps per 0.1 s.
  void step(double dt, int substeps);

  Pose2D pose(std::size_t i) const;
  /// Every robot's pose, in robot order (reuses `out`'s storage).
  void poses(std::vector<Pose2D>& out) const;
  /// Measured body velocity: forward speed (m/s) and yaw rate (rad/s).
  double linear_velocity(std::size_t i) const;
  double angular_velocity(std::size_t i) const;
  /// True if robot i touches an obstacle, a wall or another robot at the end of the last step
  /// (kStall: its move of the last substep was refused, i.e. it is stalled).
  bool in_contact(std::size_t i) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::sim
