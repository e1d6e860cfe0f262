#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "common/core/geometry.h"
#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/commands.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// The waypoint manager (thesis 4.7.2), an exterior control with its own gain:
/// a FIFO queue of world points; the robot heads for the first, which is
/// dropped once the robot is within teleop.waypoint_reached_m (12 cm). Its
/// vector points at the first waypoint (eq. 4.10's arctan, as atan2 in the
/// robot frame) with magnitude gain, shrinking linearly within
/// teleop.waypoint_slow_radius_m so the robot does not overshoot. Reset
/// (WAYPOINT_CLEAR) empties the queue. The queue holds teleop.max_waypoints
/// points in fixed storage.
class WaypointManager {
 public:
  explicit WaypointManager(const TeleopConfig& cfg);

  /// Appends `points` (all or none): refuses non-finite points, points outside
  /// [lo, hi] (the arena, when known) and a queue overflow, with a reason.
  CommandResult add(const std::vector<Vec2>& points, const std::optional<std::pair<Vec2, Vec2>>& bounds);
  void clear();
  CommandResult set_gain(double gain);

  /// Called in the control loop: drops every waypoint within reach of `position`; returns how many.
  int update(const Vec2& position);
  /// The vector towards the first waypoint, in the robot frame of `pose` (zero when empty).
  ActionVector vector(const Pose2D& pose) const;

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  /// The i-th queued waypoint (0 = the next one).
  const Vec2& at(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }
  double gain() const { return gain_; }
  std::uint64_t reached() const { return reached_; }

 private:
  TeleopConfig cfg_;
  double gain_;
  std::vector<Vec2> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t reached_ = 0;
};

}  // namespace usar::controller
