#include "sim_service/core/physics.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <map>
#include <utility>

namespace usar::sim {
namespace {

constexpr int kStaticGroup = 1;
constexpr int kRobotGroup = 2;
constexpr double kHalfHeight = 0.25;  // m: every box stands 0.5 m tall around z = 0
constexpr double kTouching = 0.005;   // m: a manifold point this close counts as contact
constexpr int kSolverIterations = 5;

btTransform planar(double x, double y, double theta) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(static_cast<btScalar>(x), static_cast<btScalar>(y), 0));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(theta)));
  return t;
}

}  // namespace

struct Physics::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::map<std::pair<double, double>, std::unique_ptr<btBoxShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btRigidBody>> robots;
  std::vector<double> cmd_linear, cmd_angular;
  std::vector<bool> contact;

  btBoxShape* box_shape(double w, double h) {
    auto& slot = shapes[{w, h}];
    if (!slot)
      slot = std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(w / 2), static_cast<btScalar>(h / 2),
                                                    static_cast<btScalar>(kHalfHeight)));
    return slot.get();
  }

  void add_static(const Box& b) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, box_shape(b.width, b.height));
    info.m_startWorldTransform = planar(b.x, b.y, b.theta);
    info.m_friction = 0.3f;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(-1);
    // Never simulated: keeps Bullet from refreshing its bounding box every substep.
    body->setActivationState(ISLAND_SLEEPING);
    world.addRigidBody(body.get(), kStaticGroup, kRobotGroup);
    statics.push_back(std::move(body));
  }
};

Physics::Physics(const std::vector<Box>& statics, const std::vector<RobotStart>& robots, const RobotBodyConfig& body)
    : impl_(std::make_unique<Impl>()) {
  auto& im = *impl_;
  im.world.setGravity(btVector3(0, 0, 0));
  // Static bodies never move: do not recompute their bounding boxes every step.
  im.world.setForceUpdateAllAabbs(false);
  // Robots meet boxes and each other, never stacks: 5 solver iterations hold
  // contacts as well as Bullet's default 10 (same penetration, measured in
  // docs/simulation.md) at two thirds of the cost.
  im.world.getSolverInfo().m_numIterations = kSolverIterations;
  for (const Box& b : statics) im.add_static(b);
  btBoxShape* shape = im.box_shape(body.size_m, body.size_m);
  btVector3 inertia(0, 0, 0);
  shape->calculateLocalInertia(static_cast<btScalar>(body.mass_kg), inertia);
  for (const RobotStart& r : robots) {
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(body.mass_kg), nullptr, shape, inertia);
    info.m_startWorldTransform = planar(r.pose.x, r.pose.y, r.pose.theta);
    info.m_friction = 0.3f;
    info.m_restitution = 0.0f;
    auto rb = std::make_unique<btRigidBody>(info);
    rb->setLinearFactor(btVector3(1, 1, 0));
    rb->setAngularFactor(btVector3(0, 0, 1));
    rb->setActivationState(DISABLE_DEACTIVATION);
    // A body turning about its principal z axis has no gyroscopic torque: skip computing it.
    rb->setFlags(rb->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    rb->setUserIndex(static_cast<int>(im.robots.size()));
    im.world.addRigidBody(rb.get(), kRobotGroup, kStaticGroup | kRobotGroup);
    im.robots.push_back(std::move(rb));
  }
  im.cmd_linear.assign(im.robots.size(), 0.0);
  im.cmd_angular.assign(im.robots.size(), 0.0);
  im.contact.assign(im.robots.size(), false);
}

Physics::~Physics() {
  auto& im = *impl_;
  for (auto& r : im.robots) im.world.removeRigidBody(r.get());
  for (auto& s : im.statics) im.world.removeRigidBody(s.get());
}

std::size_t Physics::robot_count() const { return impl_->robots.size(); }

void Physics::set_drive(std::size_t i, double linear, double angular) {
  impl_->cmd_linear[i] = linear;
  impl_->cmd_angular[i] = angular;
}

void Physics::step(double dt, int substeps) {
  auto& im = *impl_;
  const btScalar h = static_cast<btScalar>(dt / substeps);
  std::fill(im.contact.begin(), im.contact.end(), false);
  for (int s = 0; s < substeps; ++s) {
    for (std::size_t i = 0; i < im.robots.size(); ++i) {
      btRigidBody* rb = im.robots[i].get();
      // The body's x axis is its heading: drive along it.
      const btVector3 ahead = rb->getCenterOfMassTransform().getBasis().getColumn(0);
      const btScalar v = static_cast<btScalar>(im.cmd_linear[i]);
      rb->setLinearVelocity(btVector3(ahead.x() * v, ahead.y() * v, 0));
      rb->setAngularVelocity(btVector3(0, 0, static_cast<btScalar>(im.cmd_angular[i])));
    }
    im.world.stepSimulation(h, 0, h);
  }
  // Who touches what now: the contact manifolds of the last substep.
  const int manifolds = im.dispatcher.getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* pm = im.dispatcher.getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < pm->getNumContacts() && !touching; ++c)
      touching = pm->getContactPoint(c).getDistance() < kTouching;
    if (!touching) continue;
    const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    if (a >= 0) im.contact[static_cast<std::size_t>(a)] = true;
    if (b >= 0) im.contact[static_cast<std::size_t>(b)] = true;
  }
}

Pose2D Physics::pose(std::size_t i) const {
  const btTransform& t = impl_->robots[i]->getCenterOfMassTransform();
  const btVector3 ahead = t.getBasis().getColumn(0);
  return Pose2D{t.getOrigin().x(), t.getOrigin().y(), std::atan2(static_cast<double>(ahead.y()), static_cast<double>(ahead.x()))};
}

void Physics::poses(std::vector<Pose2D>& out) const {
  out.resize(impl_->robots.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = pose(i);
}

double Physics::linear_velocity(std::size_t i) const {
  const btRigidBody& rb = *impl_->robots[i];
  const btVector3 v = rb.getLinearVelocity();
  const btVector3 ahead = rb.getCenterOfMassTransform().getBasis().getColumn(0);
  return static_cast<double>(v.x() * ahead.x() + v.y() * ahead.y());
}

double Physics::angular_velocity(std::size_t i) const { return impl_->robots[i]->getAngularVelocity().z(); }

bool Physics::in_contact(std::size_t i) const { return impl_->contact[i]; }

}  // namespace usar::sim
