// Speed of the simulation alone (no DDS), on one core: every tick steps the
// physics and computes every robot's 361-beam laser, camera blobs and
// fiducials, as usar_sim does. Each benchmark iteration is one tick (0.1 s of
// sim time); `rtf` is the real-time factor (sim seconds per CPU second) and
// `peak_rss_MB` the process's peak resident memory so far (getrusage), so run
// one robot count per process for the memory column (docs/simulation.md).
//
//   build/bench/sim_bench --benchmark_filter='SimTick/.*'
//
// Worlds: the thesis's 20 m x 20 m arena at 10 % obstacle coverage, grown for
// more robots to keep ~40 m^2 of arena per robot (side sqrt(40 N), at least
// 20 m), with voids and victims scaled with the area (20 voids and 15 victims
// per 400 m^2). Robots wander with a cheap reactive rule so they keep hitting
// things (contacts cost the physics more than free space).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <map>
#include <memory>

#include "common/core/rng.h"
#include "sim_service/core/box_geometry.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/physics.h"
#include "sim_service/core/ray_caster.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {
namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

const World& bench_world(int robots) {
  static std::map<int, World> cache;
  auto it = cache.find(robots);
  if (it != cache.end()) return it->second;
  GeneratorConfig g;
  g.seed = 7;
  const double side = std::max(20.0, std::sqrt(40.0 * robots));
  const double scale = side * side / 400.0;
  g.width_m = g.height_m = side;
  g.obstacle_coverage = 0.10;
  g.max_voids = static_cast<int>(std::lround(20 * scale));
  g.real_victims = static_cast<int>(std::lround(10 * scale));
  g.negative_victims = static_cast<int>(std::lround(5 * scale));
  g.robots = robots;
  return cache.emplace(robots, generate_world(g)).first->second;
}

/// A reactive wander: turn on the spot when something is close ahead, else drive on.
Velocity wander(const Perception& p, std::size_t i) {
  const auto& r = p.laser.ranges;
  float ahead = std::numeric_limits<float>::infinity();
  for (std::size_t k = r.size() / 3; k < 2 * r.size() / 3; ++k) ahead = std::min(ahead, r[k]);
  if (ahead < 0.6f) return {0.0, (i % 2) ? 1.0 : -1.0};
  return {0.4, 0.3 * std::sin(0.05 * static_cast<double>(p.tick) + static_cast<double>(i))};
}

void run_ticks(benchmark::State& state, RayBackend rays, int substeps, ContactModel contact = ContactModel::kBullet) {
  const int robots = static_cast<int>(state.range(0));
  const World& world = bench_world(robots);
  SimConfig cfg;
  cfg.rays = rays;
  cfg.contact = contact;
  cfg.clock.physics_substeps = substeps;
  Simulation sim(world, cfg, true);
  std::vector<Perception> perception(sim.robot_count());
  for (std::size_t i = 0; i < sim.robot_count(); ++i) sim.perceive(i, perception[i]);
  std::size_t blobs = 0, fiducials = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < sim.robot_count(); ++i) sim.command(i, wander(perception[i], i), sim.tick());
    sim.step();
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      sim.perceive(i, perception[i]);
      blobs += perception[i].blobs.size();
      fiducials += perception[i].fiducials.size();
    }
  }
  const double ticks = static_cast<double>(state.iterations());
  state.counters["rtf"] = benchmark::Counter(cfg.clock.tick_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.counters["obstacles"] = static_cast<double>(world.obstacles.size());
  state.counters["arena_m"] = world.width;
  state.counters["blobs_per_scan"] = static_cast<double>(blobs) / std::max(1.0, ticks * robots);
  state.counters["fiducials_per_scan"] = static_cast<double>(fiducials) / std::max(1.0, ticks * robots);
}

/// The whole sim with the fast ray grid (what usar_sim runs).
void BM_SimTick_Grid(benchmark::State& state) { run_ticks(state, RayBackend::kGrid, SimConfig{}.clock.physics_substeps); }
/// The same with every laser beam and line of sight by Bullet's rayTest (the baseline).
void BM_SimTick_BulletRays(benchmark::State& state) { run_ticks(state, RayBackend::kBullet, SimConfig{}.clock.physics_substeps); }

/// The whole sim as BM_SimTick_Grid with sim.contact: stall (kinematic robots that stall on contact).
void BM_SimTick_Stall(benchmark::State& state) {
  run_ticks(state, RayBackend::kGrid, SimConfig{}.clock.physics_substeps, ContactModel::kStall);
}

BENCHMARK(BM_SimTick_Stall)->Arg(1)->Arg(3)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimTick_Grid)->Arg(1)->Arg(3)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimTick_BulletRays)->Arg(1)->Arg(3)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

/// One 361-beam scan from random free poses: the grid against Bullet's rayTest.
void scan_bench(benchmark::State& state, RayBackend backend) {
  const World& world = bench_world(static_cast<int>(state.range(0)));
  auto rays = make_ray_caster(backend, static_boxes(world), 0.4);
  std::vector<Pose2D> poses;
  for (const auto& r : world.robots) poses.push_back(r.pose);
  rays->set_robots(poses);
  BeamPattern beams{-kPi / 2, kPi / 360, 361, 8.0};
  std::vector<float> out(361);
  std::size_t k = 0;
  for (auto _ : state) {
    rays->scan(poses[k % poses.size()], beams, static_cast<int>(k % poses.size()), out.data());
    benchmark::DoNotOptimize(out.data());
    ++k;
  }
  state.counters["beams_per_s"] = benchmark::Counter(361.0, benchmark::Counter::kIsIterationInvariantRate);
}
void BM_Scan_Grid(benchmark::State& state) { scan_bench(state, RayBackend::kGrid); }
void BM_Scan_BulletRays(benchmark::State& state) { scan_bench(state, RayBackend::kBullet); }
BENCHMARK(BM_Scan_Grid)->Arg(3)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Scan_BulletRays)->Arg(3)->Arg(1000)->Unit(benchmark::kMicrosecond);

/// Physics alone: `robots` robots in bench_world(robots) driving forward on slow curves (they
/// end up pushing into walls), `substeps` per 0.1 s tick; `in_contact` = the fraction of robot
/// ticks in contact (stall: stalled).
void physics_ticks(benchmark::State& state, int robots, int substeps, ContactModel contact) {
  const World& world = bench_world(robots);
  Physics physics(static_boxes(world), world.robots, RobotBodyConfig{}, contact);
  std::size_t t = 0, contacts = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < physics.robot_count(); ++i)
      physics.set_drive(i, 0.4, 0.5 * std::sin(0.03 * static_cast<double>(t) + static_cast<double>(i)));
    physics.step(0.1, substeps);
    for (std::size_t i = 0; i < physics.robot_count(); ++i) contacts += physics.in_contact(i) ? 1 : 0;
    ++t;
  }
  state.counters["rtf"] = benchmark::Counter(0.1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["in_contact"] = static_cast<double>(contacts) / std::max(1.0, static_cast<double>(t) * robots);
}

/// Physics alone for 3 robots and 1 .. 16 substeps per tick (the substep choice in docs/simulation.md).
void BM_Physics(benchmark::State& state) {
  physics_ticks(state, 3, static_cast<int>(state.range(0)), ContactModel::kBullet);
}
BENCHMARK(BM_Physics)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(10)->Arg(16)->Unit(benchmark::kMicrosecond);

/// Physics alone at the default substeps for N robots: Bullet's solver against sim.contact: stall.
void BM_PhysicsContact_Bullet(benchmark::State& state) {
  physics_ticks(state, static_cast<int>(state.range(0)), SimConfig{}.clock.physics_substeps, ContactModel::kBullet);
}
void BM_PhysicsContact_Stall(benchmark::State& state) {
  physics_ticks(state, static_cast<int>(state.range(0)), SimConfig{}.clock.physics_substeps, ContactModel::kStall);
}
BENCHMARK(BM_PhysicsContact_Bullet)->Arg(3)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PhysicsContact_Stall)->Arg(3)->Arg(100)->Unit(benchmark::kMicrosecond);

/// How deep robots sink into boxes against substeps: 6 robots driving at random
/// (full speed into walls, spinning, pushing each other) in a 15 % world; the
/// counters are the worst penetration into a static box and into another robot
/// over all ticks (the substep choice in docs/simulation.md).
void BM_Penetration(benchmark::State& state) {
  GeneratorConfig g;
  g.seed = 3;
  g.obstacle_coverage = 0.15;
  g.robots = 6;
  const World world = generate_world(g);
  const std::vector<Box> statics = static_boxes(world);
  const RobotBodyConfig body;
  Physics physics(statics, world.robots, body);
  Rng rng(1);
  std::vector<double> v(world.robots.size()), w(world.robots.size());
  std::vector<Pose2D> poses;
  double worst_static = 0.0, worst_robot = 0.0;
  std::size_t t = 0;
  for (auto _ : state) {
    if (t++ % 15 == 0)
      for (std::size_t i = 0; i < v.size(); ++i) {
        v[i] = rng.uniform() < 0.8 ? body.max_linear : -body.max_linear;
        w[i] = rng.uniform() < 0.5 ? rng.uniform(-body.max_angular, body.max_angular) : 0.0;
      }
    for (std::size_t i = 0; i < v.size(); ++i) physics.set_drive(i, v[i], w[i]);
    physics.step(0.1, static_cast<int>(state.range(0)));
    physics.poses(poses);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Box b = robot_box(poses[i], body.size_m);
      for (const Box& s : statics) worst_static = std::max(worst_static, box_penetration(b, s));
      for (std::size_t j = i + 1; j < poses.size(); ++j)
        worst_robot = std::max(worst_robot, box_penetration(b, robot_box(poses[j], body.size_m)));
    }
  }
  state.counters["worst_static_mm"] = 1000 * worst_static;
  state.counters["worst_robot_mm"] = 1000 * worst_robot;
}
BENCHMARK(BM_Penetration)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(10)->Arg(12)->Iterations(3000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace usar::sim

BENCHMARK_MAIN();
