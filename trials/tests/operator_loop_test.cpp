// The simulated operator in a closed loop with the sim's own physics (stall
// contact) and laser, without DDS: a generated world, robots that follow the
// operator's waypoints like the teleoperated mediator (a pure pursuit of the
// first queued waypoint, reached within 12 cm), the map made of laser returns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "sim_service/core/generator.h"
#include "sim_service/core/physics.h"
#include "sim_service/core/ray_caster.h"
#include "trials/core/operator_model.h"

namespace usar::trials {
namespace {

using namespace bridge;

struct LoopResult {
  double explored_fraction = 0.0;
  std::uint64_t commands = 0;
  int waypoints_on_obstacles = 0;
  OperatorActivity activity;
};

LoopResult run_loop(double coverage, std::uint32_t seed, double seconds) {
  sim::GeneratorConfig g;
  g.seed = seed;
  g.obstacle_coverage = coverage;
  const sim::World w = sim::generate_world(g);
  const auto statics = sim::static_boxes(w);
  sim::RobotBodyConfig body;
  sim::Physics phys(statics, w.robots, body, sim::ContactModel::kStall);
  auto rays = sim::make_ray_caster(sim::RayBackend::kGrid, statics, body.size_m);
  std::vector<std::string> ids;
  for (const auto& r : w.robots) ids.push_back(r.id);
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  SimulatedOperator op(p, ids);
  std::vector<std::vector<Vec2>> queues(ids.size());
  std::vector<Vec2> map_points;  // the merged map: every laser return so far, one per 5 cm cell
  std::set<std::pair<int, int>> mapped;
  const sim::BeamPattern beams{-kPi / 2, kPi / 360, 361, 8.0};
  std::vector<float> ranges(361);
  LoopResult out;
  std::vector<Pose2D> poses;
  for (int tick = 0; tick < static_cast<int>(seconds * 10); ++tick) {
    phys.poses(poses);
    rays->set_robots(poses);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      rays->scan(poses[i], beams, static_cast<int>(i), ranges.data());
      for (int b = 0; b < 361; b += 4)
        if (std::isfinite(ranges[b])) {
          const double a = beams.angle_min + b * beams.increment;
          const Vec2 hit = poses[i].to_world({ranges[b] * std::cos(a), ranges[b] * std::sin(a)});
          if (mapped.insert({static_cast<int>(std::floor(hit.x() / 0.05)), static_cast<int>(std::floor(hit.y() / 0.05))})
                  .second)
            map_points.push_back(hit);
        }
    }
    if (tick % 5 == 0) {
      OperatorView v;
      v.now = SimTime::from_seconds(tick * 0.1);
      for (std::size_t i = 0; i < ids.size(); ++i) v.robots.push_back({ids[i], poses[i], queues[i], true});
      v.obstacles = map_points;
      for (const auto& c : op.decide(v)) {
        const auto* wc = std::get_if<WaypointCommand>(&c);
        if (wc == nullptr) continue;
        std::size_t r = 0;
        while (r < ids.size() && ids[r] != wc->h.robot_id) ++r;
        if (r == ids.size()) continue;
        if (wc->action == WaypointAction::kClear) queues[r].clear();
        for (const Vec2& pt : wc->points) {
          queues[r].push_back(pt);
          if (op.grid().near_obstacle(pt, 0.0)) ++out.waypoints_on_obstacles;
        }
      }
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      double lin = 0, ang = 0;
      if (!queues[i].empty()) {
        const Vec2 d = queues[i].front() - poses[i].position();
        if (d.norm() < 0.12) {
          queues[i].erase(queues[i].begin());
        } else {
          const double e = wrap_angle(std::atan2(d.y(), d.x()) - poses[i].theta);
          ang = 1.75 * std::clamp(2.0 * e / kPi, -1.0, 1.0);
          lin = std::abs(e) < kPi / 2 ? 0.5 * std::cos(e) : 0.0;
        }
      }
      phys.set_drive(i, lin, ang);
    }
    phys.step(0.1, 10);
  }
  out.explored_fraction = op.grid().explored_fraction();
  out.commands = op.commands_sent();
  out.activity = op.activity();
  return out;
}

// A competent teleoperator explores: in 5 sim minutes with 3 robots the
// searched area reaches about 0.6 of a 5 % world and 0.3 of a 20 % one (seed 3,
// measured when this test was written); the floors below are half of that, so
// the test fails when teleoperation stops working, not when it is a bit worse.
TEST(OperatorLoop, TeleoperationExploresAGeneratedWorld) {
  for (double c : {0.05, 0.20}) {
    const LoopResult r = run_loop(c, 3, 300);
    std::printf("coverage %.2f: explored %.3f, %llu commands (%llu routes, %llu replans, %llu stuck answered)\n", c,
                r.explored_fraction, static_cast<unsigned long long>(r.commands),
                static_cast<unsigned long long>(r.activity.routes), static_cast<unsigned long long>(r.activity.replans),
                static_cast<unsigned long long>(r.activity.stuck_answered));
    EXPECT_EQ(r.waypoints_on_obstacles, 0) << "a waypoint on an obstacle the operator had seen";
    EXPECT_GT(r.explored_fraction, c < 0.1 ? 0.3 : 0.15);
    EXPECT_GT(r.activity.routes, 10u);
  }
}

}  // namespace
}  // namespace usar::trials
