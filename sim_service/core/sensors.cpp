#include "sim_service/core/sensors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usar::sim {

Sensors::Sensors(const World& world, const SimConfig& cfg, bool occluded)
    : world_(world),
      cfg_(cfg),
      occluded_(occluded),
      rays_(make_ray_caster(cfg.rays, static_boxes(world), cfg.robot.size_m)) {
  const double fov = deg_to_rad(cfg_.laser.fov_deg);
  beams_.count = cfg_.laser.beams;
  beams_.angle_min = -fov / 2;
  beams_.increment = cfg_.laser.beams > 1 ? fov / (cfg_.laser.beams - 1) : 0.0;
  beams_.range = cfg_.laser.range_m;
  for (const Victim& v : world_.victims) victim_points_.push_back(v.position);
  victim_grid_.build(victim_points_, 4.0);
}

void Sensors::set_robots(const std::vector<Pose2D>& poses) {
  poses_ = poses;
  robot_points_.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) robot_points_[i] = poses[i].position();
  robot_grid_.build(robot_points_, 4.0);
  rays_->set_robots(poses);
}

void Sensors::laser(std::size_t i, LaserScan& out, Rng& noise) {
  out.angle_min = beams_.angle_min;
  out.angle_increment = beams_.increment;
  out.range_min = cfg_.laser.range_min_m;
  out.range_max = cfg_.laser.range_m;
  out.ranges.resize(static_cast<std::size_t>(beams_.count));
  rays_->scan(poses_[i], beams_, static_cast<int>(i), out.ranges.data());
  if (cfg_.laser.noise_sd_m > 0.0) {
    for (float& r : out.ranges) {
      if (!std::isfinite(r)) continue;
      const double d = std::max(0.0, r + noise.normal() * cfg_.laser.noise_sd_m);
      r = d <= cfg_.laser.range_m ? static_cast<float>(d) : std::numeric_limits<float>::infinity();
    }
  }
}

bool Sensors::visible(const Vec2& from, const Vec2& to, bool occluded) {
  return !occluded || rays_->line_of_sight(from, to);
}

void Sensors::camera(std::size_t i, std::vector<Blob>& out) {
  out.clear();
  const Pose2D& p = poses_[i];
  const double half_fov = deg_to_rad(cfg_.camera.fov_deg) / 2;
  const double range = cfg_.camera.range_m;
  auto consider = [&](const Vec2& target, double size, BlobColour colour) {
    const double d = p.distance_to(target);
    if (d > range || d < 1e-9) return;
    const double bearing = p.bearing_to(target);
    if (std::abs(bearing) > half_fov) return;
    if (!visible(p.position(), target, occluded_)) return;
    Blob blob;
    blob.colour = colour;
    blob.bearing = bearing;
    blob.range = d;
    blob.angular_width = 2 * std::atan2(size / 2, d);
    blob.angular_height = blob.angular_width;
    out.push_back(blob);
  };
  scratch_.clear();
  victim_grid_.near(p.position(), range, [&](std::size_t v) { scratch_.push_back(v); });
  std::sort(scratch_.begin(), scratch_.end());
  for (std::size_t v : scratch_) {
    const Victim& victim = world_.victims[v];
    const double d = p.distance_to(victim.position);
    // Beyond the identification range a real and a negative victim look the same.
    const BlobColour c = d > cfg_.camera.identify_range_m ? BlobColour::kAmbiguous
                                                          : (victim.real ? BlobColour::kGreen : BlobColour::kBlue);
    consider(victim.position, kVictimSize, c);
  }
  scratch_.clear();
  robot_grid_.near(p.position(), range, [&](std::size_t j) {
    if (j != i) scratch_.push_back(j);
  });
  std::sort(scratch_.begin(), scratch_.end());
  for (std::size_t j : scratch_) consider(poses_[j].position(), cfg_.robot.size_m, BlobColour::kRed);
}

void Sensors::fiducials(std::size_t i, std::vector<FiducialReading>& out) {
  out.clear();
  const Pose2D& p = poses_[i];
  const double half_fov = deg_to_rad(cfg_.fiducial.fov_deg) / 2;
  scratch_.clear();
  victim_grid_.near(p.position(), cfg_.fiducial.range_m, [&](std::size_t v) { scratch_.push_back(v); });
  std::sort(scratch_.begin(), scratch_.end());
  for (std::size_t v : scratch_) {
    const Victim& victim = world_.victims[v];
    const double d = p.distance_to(victim.position);
    if (d > cfg_.fiducial.range_m) continue;
    const double bearing = p.bearing_to(victim.position);
    if (std::abs(bearing) > half_fov) continue;
    if (!visible(p.position(), victim.position, true)) continue;
    out.push_back({victim.fiducial_id, bearing, d});
  }
}

}  // namespace usar::sim
