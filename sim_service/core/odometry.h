#pragma once

#include <cstdint>

#include "common/core/geometry.h"
#include "common/core/rng.h"
#include "sim_service/core/sim_config.h"

namespace usar::sim {

/// A robot's odometry. Off (the thesis's perfect localisation, the default), it
/// reports the true pose. On, it integrates the true motion of each tick with
/// random errors that grow like a random walk with the distance travelled and
/// the angle turned: per tick, the distance travelled ds (m) gets an error of
/// sd linear_noise_per_m * sqrt(ds), and the heading an error of sd
/// angular_noise_per_rad * sqrt(|dtheta| + ds) (rad; turning and driving both
/// drift the heading), so after 1 m straight the position sd is about
/// linear_noise_per_m. Deterministic for a seed.
class Odometry {
 public:
  Odometry(const Pose2D& start, const OdometryConfig& cfg, std::uint64_t seed);

  /// Advances by the true motion from `before` to `after` (one tick) and returns the odometry pose.
  const Pose2D& update(const Pose2D& before, const Pose2D& after);
  const Pose2D& pose() const { return pose_; }

 private:
  OdometryConfig cfg_;
  Rng rng_;
  Pose2D pose_;
};

}  // namespace usar::sim
