#include "sim_service/core/physics.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>

namespace usar::sim {

struct Physics::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btRigidBody>> robots;
  std::vector<double> cmd_linear, cmd_angular;
  std::vector<bool> contact;

  btCollisionShape* box_shape(double w, double h) {
    shapes.push_back(std::make_unique<btBoxShape>(btVector3(w / 2, h / 2, 0.25)));
    return shapes.back().get();
  }

  void add_static(const Box& b) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(b.x, b.y, 0));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), b.theta));
    motion_states.push_back(std::make_unique<btDefaultMotionState>(t));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, motion_states.back().get(), box_shape(b.width, b.height));
    info.m_friction = 0.3;
    statics.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(statics.back().get(), kStaticGroup, kStaticGroup | kRobotGroup);
  }
};

Physics::Physics(const World& w, const RobotBodyConfig& body) : impl_(std::make_unique<Impl>()) {
  auto& im = *impl_;
  im.world.setGravity(btVector3(0, 0, 0));
  for (const Box& b : arena_walls(w)) im.add_static(b);
  for (const Box& b : w.obstacles) im.add_static(b);
  btCollisionShape* shape = im.box_shape(body.size_m, body.size_m);
  btVector3 inertia(0, 0, 0);
  shape->calculateLocalInertia(body.mass_kg, inertia);
  for (const RobotStart& r : w.robots) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(r.pose.x, r.pose.y, 0));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), r.pose.theta));
    im.motion_states.push_back(std::make_unique<btDefaultMotionState>(t));
    btRigidBody::btRigidBodyConstructionInfo info(body.mass_kg, im.motion_states.back().get(), shape, inertia);
    info.m_friction = 0.3;
    info.m_restitution = 0.0;
    auto rb = std::make_unique<btRigidBody>(info);
    rb->setLinearFactor(btVector3(1, 1, 0));
    rb->setAngularFactor(btVector3(0, 0, 1));
    rb->setActivationState(DISABLE_DEACTIVATION);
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
  const double h = dt / substeps;
  for (int s = 0; s < substeps; ++s) {
    for (std::size_t i = 0; i < im.robots.size(); ++i) {
      btRigidBody* rb = im.robots[i].get();
      const double yaw = pose(i).theta;
      rb->setLinearVelocity(btVector3(im.cmd_linear[i] * std::cos(yaw), im.cmd_linear[i] * std::sin(yaw), 0));
      rb->setAngularVelocity(btVector3(0, 0, im.cmd_angular[i]));
    }
    im.world.stepSimulation(h, 0);
  }
  std::fill(im.contact.begin(), im.contact.end(), false);
  const int manifolds = im.dispatcher.getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* pm = im.dispatcher.getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < pm->getNumContacts(); ++c)
      if (pm->getContactPoint(c).getDistance() < 0.005) touching = true;
    if (!touching) continue;
    const int a = robot_of(pm->getBody0()), b = robot_of(pm->getBody1());
    if (a >= 0) im.contact[static_cast<std::size_t>(a)] = true;
    if (b >= 0) im.contact[static_cast<std::size_t>(b)] = true;
  }
}

Pose2D Physics::pose(std::size_t i) const {
  const btTransform& t = impl_->robots[i]->getCenterOfMassTransform();
  btScalar yaw, pitch, roll;
  t.getBasis().getEulerZYX(yaw, pitch, roll);
  return Pose2D{t.getOrigin().x(), t.getOrigin().y(), wrap_angle(yaw)};
}

double Physics::linear_velocity(std::size_t i) const {
  const btVector3 v = impl_->robots[i]->getLinearVelocity();
  const double yaw = pose(i).theta;
  return v.x() * std::cos(yaw) + v.y() * std::sin(yaw);
}

double Physics::angular_velocity(std::size_t i) const { return impl_->robots[i]->getAngularVelocity().z(); }

bool Physics::in_contact(std::size_t i) const { return impl_->contact[i]; }

btCollisionWorld* Physics::collision_world() const { return &impl_->world; }

int Physics::robot_of(const void* obj) const {
  for (std::size_t i = 0; i < impl_->robots.size(); ++i)
    if (static_cast<const btCollisionObject*>(impl_->robots[i].get()) == obj) return static_cast<int>(i);
  return -1;
}

}  // namespace usar::sim
