#include "sim_service/core/bullet_rays.h"

#include <btBulletCollisionCommon.h>

#include <cmath>
#include <limits>

namespace usar::sim {
namespace {

constexpr int kStaticGroup = 1;
constexpr int kRobotGroup = 2;
constexpr double kHalfHeight = 0.25;  // m: boxes stand on the floor around the scan plane z = 0

/// Closest hit, ignoring one collision object (the scanning robot's own body).
struct IgnoreSelf : btCollisionWorld::ClosestRayResultCallback {
  IgnoreSelf(const btVector3& from, const btVector3& to, const btCollisionObject* self)
      : ClosestRayResultCallback(from, to), self_(self) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (static_cast<const btCollisionObject*>(proxy->m_clientObject) == self_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  const btCollisionObject* self_;
};

btTransform planar(double x, double y, double theta) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(static_cast<btScalar>(x), static_cast<btScalar>(y), 0));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(theta)));
  return t;
}

}  // namespace

struct BulletRays::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::map<std::pair<double, double>, std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btCollisionObject>> robots;
  double robot_size = 0.4;
};

BulletRays::BulletRays(const std::vector<Box>& statics, double robot_size) : impl_(std::make_unique<Impl>()) {
  impl_->robot_size = robot_size;
  for (const Box& b : statics) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape_for(b.width, b.height));
    obj->setWorldTransform(planar(b.x, b.y, b.theta));
    impl_->world.addCollisionObject(obj.get(), kStaticGroup, kStaticGroup | kRobotGroup);
    impl_->statics.push_back(std::move(obj));
  }
}

BulletRays::~BulletRays() {
  for (auto& o : impl_->robots) impl_->world.removeCollisionObject(o.get());
  for (auto& o : impl_->statics) impl_->world.removeCollisionObject(o.get());
}

btCollisionShape* BulletRays::shape_for(double width, double height) {
  auto& slot = impl_->shapes[{width, height}];
  if (!slot) {
    auto mesh = std::make_unique<btTriangleMesh>();
    const btScalar hx = static_cast<btScalar>(width / 2), hy = static_cast<btScalar>(height / 2);
    const btScalar hz = static_cast<btScalar>(kHalfHeight);
    const btVector3 c[4] = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
    for (int i = 0; i < 4; ++i) {
      const btVector3 a = c[i], b = c[(i + 1) % 4];
      const btVector3 a0 = a - btVector3(0, 0, hz), b0 = b - btVector3(0, 0, hz);
      const btVector3 a1 = a + btVector3(0, 0, hz), b1 = b + btVector3(0, 0, hz);
      mesh->addTriangle(a0, b0, b1);
      mesh->addTriangle(a0, b1, a1);
    }
    slot = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
    impl_->meshes.push_back(std::move(mesh));
  }
  return slot.get();
}

void BulletRays::set_robots(const std::vector<Pose2D>& poses) {
  auto& im = *impl_;
  while (im.robots.size() < poses.size()) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape_for(im.robot_size, im.robot_size));
    obj->setWorldTransform(planar(poses[im.robots.size()].x, poses[im.robots.size()].y, 0));
    im.world.addCollisionObject(obj.get(), kRobotGroup, kStaticGroup | kRobotGroup);
    im.robots.push_back(std::move(obj));
  }
  while (im.robots.size() > poses.size()) {
    im.world.removeCollisionObject(im.robots.back().get());
    im.robots.pop_back();
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    im.robots[i]->setWorldTransform(planar(poses[i].x, poses[i].y, poses[i].theta));
    im.world.updateSingleAabb(im.robots[i].get());
  }
}

void BulletRays::scan(const Pose2D& sensor, const BeamPattern& beams, int self, float* out) {
  auto& im = *impl_;
  const btCollisionObject* self_obj =
      self >= 0 && static_cast<std::size_t>(self) < im.robots.size() ? im.robots[static_cast<std::size_t>(self)].get() : nullptr;
  const btVector3 from(static_cast<btScalar>(sensor.x), static_cast<btScalar>(sensor.y), 0);
  for (int k = 0; k < beams.count; ++k) {
    const double a = sensor.theta + beams.angle_min + beams.increment * k;
    const btVector3 to(static_cast<btScalar>(sensor.x + beams.range * std::cos(a)),
                       static_cast<btScalar>(sensor.y + beams.range * std::sin(a)), 0);
    IgnoreSelf cb(from, to, self_obj);
    im.world.rayTest(from, to, cb);
    out[k] = cb.hasHit() ? static_cast<float>(static_cast<double>(cb.m_closestHitFraction) * beams.range)
                         : std::numeric_limits<float>::infinity();
  }
}

bool BulletRays::line_of_sight(const Vec2& a, const Vec2& b) {
  const btVector3 from(static_cast<btScalar>(a.x()), static_cast<btScalar>(a.y()), 0);
  const btVector3 to(static_cast<btScalar>(b.x()), static_cast<btScalar>(b.y()), 0);
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  cb.m_collisionFilterGroup = kRobotGroup;
  cb.m_collisionFilterMask = kStaticGroup;
  impl_->world.rayTest(from, to, cb);
  return !cb.hasHit();
}

}  // namespace usar::sim
