#include "sim_service/core/sensors.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <limits>

namespace usar::sim {
namespace {

/// Closest hit that ignores one collision object (the robot's own body).
struct IgnoreSelfCallback : btCollisionWorld::ClosestRayResultCallback {
  IgnoreSelfCallback(const btVector3& from, const btVector3& to, const btCollisionObject* self)
      : ClosestRayResultCallback(from, to), self_(self) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (static_cast<const btCollisionObject*>(proxy->m_clientObject) == self_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  const btCollisionObject* self_;
};

}  // namespace

Sensors::Sensors(const World& world, const SimConfig& cfg, bool occluded)
    : world_(world), cfg_(cfg), occluded_(occluded) {}

void Sensors::laser(const Physics& physics, std::size_t i, LaserScan& out, Rng& noise) const {
  const auto& lc = cfg_.laser;
  const double fov = deg_to_rad(lc.fov_deg);
  out.angle_min = -fov / 2;
  out.angle_increment = lc.beams > 1 ? fov / (lc.beams - 1) : 0.0;
  out.range_min = lc.range_min_m;
  out.range_max = lc.range_m;
  out.ranges.resize(static_cast<std::size_t>(lc.beams));
  const Pose2D p = physics.pose(i);
  const btCollisionObject* self = nullptr;
  {
    // Find our own body: the first object whose owner is robot i.
    const auto& objs = physics.collision_world()->getCollisionObjectArray();
    for (int k = 0; k < objs.size(); ++k)
      if (physics.robot_of(objs[k]) == static_cast<int>(i)) self = objs[k];
  }
  const btVector3 from(p.x, p.y, 0);
  for (int b = 0; b < lc.beams; ++b) {
    const double a = p.theta + out.angle_min + out.angle_increment * b;
    const btVector3 to(p.x + lc.range_m * std::cos(a), p.y + lc.range_m * std::sin(a), 0);
    IgnoreSelfCallback cb(from, to, self);
    physics.collision_world()->rayTest(from, to, cb);
    float r = std::numeric_limits<float>::infinity();
    if (cb.hasHit()) {
      double d = cb.m_closestHitFraction * lc.range_m;
      if (lc.noise_sd_m > 0) d = std::max(0.0, d + noise.normal() * lc.noise_sd_m);
      r = static_cast<float>(d);
    }
    out.ranges[static_cast<std::size_t>(b)] = r;
  }
}

bool Sensors::line_of_sight(const Physics& physics, const Vec2& a, const Vec2& b) const {
  btCollisionWorld::ClosestRayResultCallback cb(btVector3(a.x(), a.y(), 0), btVector3(b.x(), b.y(), 0));
  cb.m_collisionFilterGroup = Physics::kRobotGroup;
  cb.m_collisionFilterMask = Physics::kStaticGroup;
  physics.collision_world()->rayTest(cb.m_rayFromWorld, cb.m_rayToWorld, cb);
  return !cb.hasHit();
}

void Sensors::camera(const Physics& physics, std::size_t i, std::vector<Blob>& out) const {
  out.clear();
  const Pose2D p = physics.pose(i);
  const double half_fov = deg_to_rad(cfg_.camera.fov_deg) / 2;
  auto consider = [&](const Vec2& target, double size, BlobColour true_colour, bool is_victim) {
    const double d = p.distance_to(target);
    if (d > cfg_.camera.range_m || d < 1e-6) return;
    const double bearing = p.bearing_to(target);
    if (std::abs(bearing) > half_fov) return;
    if (occluded_ && !line_of_sight(physics, p.position(), target)) return;
    Blob blob;
    blob.colour = (is_victim && d > cfg_.camera.identify_range_m) ? BlobColour::kAmbiguous : true_colour;
    blob.bearing = bearing;
    blob.range = d;
    blob.angular_width = 2 * std::atan2(size / 2, d);
    blob.angular_height = blob.angular_width;
    out.push_back(blob);
  };
  for (const Victim& v : world_.victims)
    consider(v.position, kVictimSize, v.real ? BlobColour::kGreen : BlobColour::kBlue, true);
  for (std::size_t j = 0; j < physics.robot_count(); ++j)
    if (j != i) consider(physics.pose(j).position(), cfg_.robot.size_m, BlobColour::kRed, false);
}

void Sensors::fiducials(const Physics& physics, std::size_t i, std::vector<FiducialReading>& out) const {
  out.clear();
  const Pose2D p = physics.pose(i);
  const double half_fov = deg_to_rad(cfg_.fiducial.fov_deg) / 2;
  for (const Victim& v : world_.victims) {
    const double d = p.distance_to(v.position);
    if (d > cfg_.fiducial.range_m) continue;
    const double bearing = p.bearing_to(v.position);
    if (std::abs(bearing) > half_fov) continue;
    if (!line_of_sight(physics, p.position(), v.position)) continue;
    out.push_back({v.fiducial_id, bearing, d});
  }
}

}  // namespace usar::sim
