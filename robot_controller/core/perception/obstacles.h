#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "common/core/perception.h"

namespace usar::controller {

/// One laser return: an obstacle point in the robot frame (x ahead, y left).
struct ObstacleReturn {
  double range = 0.0;    ///< m from the laser (the robot's centre)
  double bearing = 0.0;  ///< rad, + = left
  double cos_b = 1.0;    ///< cos(bearing), sin(bearing): the unit vector towards the return
  double sin_b = 0.0;
  double x() const { return range * cos_b; }
  double y() const { return range * sin_b; }
};

/// The obstacles perceptual schema (thesis 4.5.1): "each point returned by the
/// laser range finder has a direction and distance, and is considered an
/// obstacle". Every return of one cycle, with range and bearing.
///
/// A beam reading +inf (nothing within range_max, REP 117) is no obstacle; NaN,
/// negative readings and readings below range_min are invalid and counted. The
/// beams' unit vectors are cached, so a cycle costs no trigonometry while the
/// scan layout stays the same.
class ObstaclesSchema {
 public:
  /// Reserves room for `max_beams` so update() never allocates for scans up to that size.
  explicit ObstaclesSchema(std::size_t max_beams = 2048);

  /// Called in the control loop once per cycle.
  void update(const LaserScan& scan);

  const std::vector<ObstacleReturn>& returns() const { return returns_; }
  /// Distance of the nearest return, +inf if there is none.
  double nearest() const { return nearest_; }
  /// Beams this cycle whose reading was invalid (NaN, negative, below range_min).
  int invalid_beams() const { return invalid_; }
  /// Each return's weight in sums over returns, so their strength does not
  /// depend on the beam count: the beam spacing relative to the thesis's 0.5 deg SICK.
  double beam_weight() const { return beam_weight_; }
  /// Unit vector of beam `i` of the current scan (robot frame), cached.
  double beam_cos(std::size_t i) const { return cos_[i]; }
  double beam_sin(std::size_t i) const { return sin_[i]; }
  /// Field of view of the current scan (rad), for telling what the laser can see.
  double angle_min() const { return angle_min_; }
  double angle_max() const { return angle_max_; }

 private:
  std::vector<double> cos_;
  std::vector<double> sin_;
  double cached_min_ = std::numeric_limits<double>::quiet_NaN();
  double cached_inc_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<ObstacleReturn> returns_;
  double nearest_ = std::numeric_limits<double>::infinity();
  int invalid_ = 0;
  double beam_weight_ = 1.0;
  double angle_min_ = 0.0;
  double angle_max_ = 0.0;
};

}  // namespace usar::controller
