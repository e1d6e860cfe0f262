#include "sim_service/core/odometry.h"

#include <cmath>

namespace usar::sim {

Odometry::Odometry(const Pose2D& start, const OdometryConfig& cfg, std::uint64_t seed)
    : cfg_(cfg), rng_(seed), pose_(start) {}

const Pose2D& Odometry::update(const Pose2D& before, const Pose2D& after) {
  if (!cfg_.drift) {
    pose_ = after;
    return pose_;
  }
  // The true motion in the robot's frame at the start of the tick.
  const Vec2 local = before.to_local(after.position());
  const double dtheta = wrap_angle(after.theta - before.theta);
  const double ds = local.norm();
  Vec2 noisy = local;
  if (ds > 0.0) noisy *= (ds + rng_.normal() * cfg_.linear_noise_per_m * std::sqrt(ds)) / ds;
  const double noisy_dtheta = dtheta + rng_.normal() * cfg_.angular_noise_per_rad * std::sqrt(std::abs(dtheta) + ds);
  const Vec2 moved = pose_.to_world(noisy);
  pose_ = Pose2D{moved.x(), moved.y(), wrap_angle(pose_.theta + noisy_dtheta)};
  return pose_;
}

}  // namespace usar::sim
