#include "sim_service/core/physics.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "sim_service/core/box_geometry.h"
#include "sim_service/core/point_grid.h"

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

/// Differential drive for `h` s from `p` at (v m/s, w rad/s), integrated as Bullet integrates
/// a body whose velocity is set along its heading at the start of the step.
Pose2D drive(const Pose2D& p, double v, double w, double h) {
  return Pose2D{p.x + v * std::cos(p.theta) * h, p.y + v * std::sin(p.theta) * h, wrap_angle(p.theta + w * h)};
}

/// Whether a body overlaps a static box the broadphase reports near it (exact test, touching is free).
struct StaticOverlap final : btBroadphaseAabbCallback {
  StaticOverlap(const std::vector<Box>& all, const Box& tested) : boxes(all), body(tested) {}
  bool process(const btBroadphaseProxy* proxy) override {
    const int k = static_cast<const btCollisionObject*>(proxy->m_clientObject)->getUserIndex2();
    if (!hit && k >= 0) hit = box_penetration(body, boxes[static_cast<std::size_t>(k)]) > 0.0;
    return !hit;
  }
  const std::vector<Box>& boxes;
  const Box& body;
  bool hit = false;
};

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

  // ContactModel::kStall: kinematic robots (no Bullet bodies), reused every substep.
  ContactModel model = ContactModel::kBullet;
  double size = 0.0;
  std::vector<Box> static_boxes;
  std::vector<Pose2D> kin, candidate;
  std::vector<double> kin_linear, kin_angular;  // the drive of the last substep if it moved, else 0
  std::vector<char> moving, clear, blocked;
  std::vector<Vec2> centres;
  PointGrid grid;

  bool overlaps_static(const Box& body) {
    const Aabb a = box_aabb(body);
    constexpr double kSlack = 1e-3;  // m: Bullet's AABBs are single precision
    StaticOverlap test(static_boxes, body);
    broadphase.aabbTest(btVector3(static_cast<btScalar>(a.x0 - kSlack), static_cast<btScalar>(a.y0 - kSlack), -1),
                        btVector3(static_cast<btScalar>(a.x1 + kSlack), static_cast<btScalar>(a.y1 + kSlack), 1), test);
    return test.hit;
  }

  /// One kinematic substep of `h` s: a robot moves to its candidate pose if that
  /// overlaps no static box, no other robot where it is and no other robot where
  /// that one moves (if it may: free of statics and of robots where they are);
  /// otherwise it keeps its pose and stalls. Each robot's verdict depends only
  /// on the poses at the start of the substep, never on the robots' order.
  void stall_substep(double h) {
    const std::size_t n = kin.size();
    const double pair_reach = 2.0 * size * std::sqrt(0.5);  // centres farther apart than this never overlap
    double reach = 0.0;                                       // the longest centre move of this substep
    for (std::size_t i = 0; i < n; ++i) {
      moving[i] = cmd_linear[i] != 0.0 || cmd_angular[i] != 0.0;
      candidate[i] = moving[i] ? drive(kin[i], cmd_linear[i], cmd_angular[i], h) : kin[i];
      reach = std::max(reach, (candidate[i].position() - kin[i].position()).norm());
      centres[i] = kin[i].position();
    }
    grid.build(centres, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      clear[i] = 0;
      if (!moving[i]) continue;
      const Box body = robot_box(candidate[i], size);
      bool ok = !overlaps_static(body);
      if (ok)
        grid.near(candidate[i].position(), pair_reach, [&](std::size_t j) {
          if (ok && j != i) ok = box_penetration(body, robot_box(kin[j], size)) <= 0.0;
        });
      clear[i] = ok ? 1 : 0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      blocked[i] = 0;
      if (!clear[i]) continue;
      const Box body = robot_box(candidate[i], size);
      grid.near(candidate[i].position(), pair_reach + reach, [&](std::size_t j) {
        if (!blocked[i] && j != i && clear[j] && box_penetration(body, robot_box(candidate[j], size)) > 0.0)
          blocked[i] = 1;
      });
    }
    for (std::size_t i = 0; i < n; ++i) {
      const bool moves = clear[i] && !blocked[i];
      if (moves) kin[i] = candidate[i];
      kin_linear[i] = moves ? cmd_linear[i] : 0.0;
      kin_angular[i] = moves ? cmd_angular[i] : 0.0;
      contact[i] = moving[i] && !moves;
    }
  }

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
    body->setUserIndex2(static_cast<int>(statics.size()));
    // Never simulated: keeps Bullet from refreshing its bounding box every substep.
    body->setActivationState(ISLAND_SLEEPING);
    world.addRigidBody(body.get(), kStaticGroup, kRobotGroup);
    statics.push_back(std::move(body));
  }
};

Physics::Physics(const std::vector<Box>& statics, const std::vector<RobotStart>& robots, const RobotBodyConfig& body,
                 ContactModel contact)
    : impl_(std::make_unique<Impl>()) {
  auto& im = *impl_;
  im.model = contact;
  im.world.setGravity(btVector3(0, 0, 0));
  // Static bodies never move: do not recompute their bounding boxes every step.
  im.world.setForceUpdateAllAabbs(false);
  // Robots meet boxes and each other, never stacks: 5 solver iterations hold
  // contacts as well as Bullet's default 10 (same penetration, measured in
  // docs/simulation.md) at two thirds of the cost.
  im.world.getSolverInfo().m_numIterations = kSolverIterations;
  for (const Box& b : statics) im.add_static(b);
  im.cmd_linear.assign(robots.size(), 0.0);
  im.cmd_angular.assign(robots.size(), 0.0);
  im.contact.assign(robots.size(), false);
  if (contact == ContactModel::kStall) {
    im.size = body.size_m;
    im.static_boxes = statics;
    for (const RobotStart& r : robots) im.kin.push_back(Pose2D{r.pose.x, r.pose.y, wrap_angle(r.pose.theta)});
    im.candidate = im.kin;
    im.kin_linear.assign(robots.size(), 0.0);
    im.kin_angular.assign(robots.size(), 0.0);
    im.moving.assign(robots.size(), 0);
    im.clear.assign(robots.size(), 0);
    im.blocked.assign(robots.size(), 0);
    im.centres.resize(robots.size());
    return;
  }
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
}

Physics::~Physics() {
  auto& im = *impl_;
  for (auto& r : im.robots) im.world.removeRigidBody(r.get());
  for (auto& s : im.statics) im.world.removeRigidBody(s.get());
}

std::size_t Physics::robot_count() const { return impl_->cmd_linear.size(); }

void Physics::set_drive(std::size_t i, double linear, double angular) {
  impl_->cmd_linear[i] = linear;
  impl_->cmd_angular[i] = angular;
}

void Physics::step(double dt, int substeps) {
  auto& im = *impl_;
  if (im.model == ContactModel::kStall) {
    for (int s = 0; s < substeps; ++s) im.stall_substep(dt / substeps);
    return;
  }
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
  if (impl_->model == ContactModel::kStall) return impl_->kin[i];
  const btTransform& t = impl_->robots[i]->getCenterOfMassTransform();
  const btVector3 ahead = t.getBasis().getColumn(0);
  return Pose2D{t.getOrigin().x(), t.getOrigin().y(), std::atan2(static_cast<double>(ahead.y()), static_cast<double>(ahead.x()))};
}

void Physics::poses(std::vector<Pose2D>& out) const {
  out.resize(robot_count());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = pose(i);
}

double Physics::linear_velocity(std::size_t i) const {
  if (impl_->model == ContactModel::kStall) return impl_->kin_linear[i];
  const btRigidBody& rb = *impl_->robots[i];
  const btVector3 v = rb.getLinearVelocity();
  const btVector3 ahead = rb.getCenterOfMassTransform().getBasis().getColumn(0);
  return static_cast<double>(v.x() * ahead.x() + v.y() * ahead.y());
}

double Physics::angular_velocity(std::size_t i) const {
  if (impl_->model == ContactModel::kStall) return impl_->kin_angular[i];
  return impl_->robots[i]->getAngularVelocity().z();
}

bool Physics::in_contact(std::size_t i) const { return impl_->contact[i]; }

}  // namespace usar::sim
