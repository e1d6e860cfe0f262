#pragma once

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "sim_service/core/ray_caster.h"

class btCollisionObject;
class btCollisionShape;
class btTriangleMesh;

namespace usar::sim {

/// The reference ray caster: Bullet's btCollisionWorld::rayTest against every
/// static box and robot as its own collision object (as in the physics world),
/// in Bullet's dynamic AABB tree broadphase. Boxes are exact triangle meshes of
/// their four sides: Bullet's ray test against a btBoxShape is approximate
/// (its GJK-based convex cast misses the true surface by up to millimetres, and
/// by decimetres at grazing incidence), so it could not serve as a reference.
class BulletRays final : public RayCaster {
 public:
  BulletRays(const std::vector<Box>& statics, double robot_size);
  ~BulletRays() override;
  BulletRays(const BulletRays&) = delete;
  BulletRays& operator=(const BulletRays&) = delete;

  void set_robots(const std::vector<Pose2D>& poses) override;
  void scan(const Pose2D& sensor, const BeamPattern& beams, int self, float* out) override;
  bool line_of_sight(const Vec2& a, const Vec2& b) override;
  const char* name() const override { return "bullet"; }

 private:
  btCollisionShape* shape_for(double width, double height);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::sim
