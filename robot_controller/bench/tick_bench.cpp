// The cost of one control tick (RobotController::tick) with a 361-beam scan,
// camera blobs and fiducials, on frames recorded from a closed loop in a toy
// world with obstacles and victims (so the map, the search map, the FSM and
// the evaluator all work as in a run). Baselines in the same run: the laser
// copy the node does per frame, and the thesis's explore behaviour alone. And
// the map update alone (one cycle: decay and the frame's returns), in the tiled
// grid and in the dense grid it replaced (kept as a test reference), for the
// default arena and for a 200 m one.
//
//   build/bench/controller_tick_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// After Google Benchmark's table it prints the ratios to the same-run baselines and the
// controller_tick_bench-result line (bench/support/gbench.h).
#include <benchmark/benchmark.h>

#include <vector>

#include "bench/support/gbench.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/core/schema_types.h"
#include "common/tests/dense_occupancy_grid.h"
#include "robot_controller/tests/toy_world.h"

namespace usar::controller {
namespace {

toy::World bench_world() {
  toy::World w(20.0, 20.0);
  const double xs[] = {3, 5.5, 8, 11, 14, 17};
  for (double x : xs)
    for (double y : xs) w.add_box({x, y, x + 0.5, y + 0.5});
  w.add_victim({{4.2, 9.0}, true, 1});
  w.add_victim({{12.5, 4.1}, false, 2});
  w.add_victim({{9.4, 15.8}, true, 3});
  return w;
}

ControllerConfig bench_config(Mode mode) {
  ControllerConfig c;
  c.mediator.mode = mode;
  c.map.width_m = 21.0;  // the default arena plus margin: a 1050 x 1050 grid of 2 cm cells
  c.map.height_m = 21.0;
  c.map.origin_x_m = -0.5;
  c.map.origin_y_m = -0.5;
  return c;
}

// 600 frames (one simulated minute) of a robot exploring the bench world.
const std::vector<Perception>& frames() {
  static const std::vector<Perception> kFrames = [] {
    std::vector<Perception> out;
    const toy::World w = bench_world();
    RobotController c("robot_1", bench_config(Mode::kAutonomous));
    toy::Plant plant;
    plant.pose = {2.0, 2.0, 0.7};
    for (Tick k = 0; k < 600; ++k) {
      Perception p;
      w.perceive(plant.pose, k, p);
      plant.step(c.tick(p).command, 0.1);
      out.push_back(std::move(p));
    }
    return out;
  }();
  return kFrames;
}

void run_ticks(benchmark::State& state, Mode mode) {
  const auto& f = frames();
  RobotController c("robot_1", bench_config(mode));
  if (mode != Mode::kAutonomous) {
    JoystickInput j{0.6, 0.2, false};
    c.joystick(j, SimTime{});
    WaypointInput wp;
    wp.points = {{10.0, 10.0}, {18.0, 2.0}};
    c.waypoints(wp, SimTime{});
  }
  Perception p = f.front();
  Tick tick = 0;
  for (int k = 0; k < 100; ++k) {  // warm up: the map and memories fill, buffers reach their sizes
    p = f[tick % f.size()];
    p.tick = tick;
    p.stamp = SimTime::from_ms(static_cast<std::int64_t>(tick) * 100);
    c.tick(p);
    ++tick;
  }
  // Each iteration copies the next recorded frame into the perception (as the
  // node's conversion does, ~0.1 us: BM_BaselineLaserCopy) and runs one tick.
  for (auto _ : state) {
    const Perception& src = f[tick % f.size()];
    p.pose = src.pose;
    p.laser.ranges.assign(src.laser.ranges.begin(), src.laser.ranges.end());
    p.blobs.assign(src.blobs.begin(), src.blobs.end());
    p.fiducials.assign(src.fiducials.begin(), src.fiducials.end());
    p.tick = tick;
    p.stamp = SimTime::from_ms(static_cast<std::int64_t>(tick) * 100);
    if (mode != Mode::kAutonomous) c.joystick({0.6, 0.2, false}, p.stamp);  // keep the stick fresh
    benchmark::DoNotOptimize(c.tick(p));
    ++tick;
  }
  state.counters["beams"] = static_cast<double>(p.laser.ranges.size());
}

void BM_ControlTickAutonomous(benchmark::State& state) { run_ticks(state, Mode::kAutonomous); }
BENCHMARK(BM_ControlTickAutonomous);

// Weighted mode with a held joystick and queued waypoints: three sources evaluated.
void BM_ControlTickWeightedWithOperator(benchmark::State& state) { run_ticks(state, Mode::kWeighted); }
BENCHMARK(BM_ControlTickWeightedWithOperator);

// Baseline: copying the 361 ranges out of a frame (what the node does per frame anyway).
void BM_BaselineLaserCopy(benchmark::State& state) {
  const auto& f = frames();
  std::vector<float> ranges;
  ranges.reserve(1024);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& src = f[k++ % f.size()].laser.ranges;
    ranges.assign(src.begin(), src.end());
    benchmark::DoNotOptimize(ranges.data());
  }
}
BENCHMARK(BM_BaselineLaserCopy);

// Baseline: the thesis's explore behaviour alone (obstacles schema + four motor schemas), no map, FSM or mediator.
void BM_BaselineExploreBehaviourOnly(benchmark::State& state) {
  const auto& f = frames();
  ObstaclesSchema obstacles;
  Behaviour b(thesis_explore_behaviour(), 1);
  std::vector<SchemaOutput> out(kMaxSchemasPerBehaviour);
  std::size_t k = 0;
  for (auto _ : state) {
    const Perception& p = f[k++ % f.size()];
    obstacles.update(p.laser);
    SchemaContext ctx{p, obstacles, Vec2(10.0, 10.0)};
    benchmark::DoNotOptimize(b.evaluate(ctx, out));
  }
}
BENCHMARK(BM_BaselineExploreBehaviourOnly);

// The map update of one tick, as RobotController::tick does it: begin_cycle, then
// one hit per laser return, on the recorded frames. Arg: the extent in metres.
template <class Grid>
void map_cycles(benchmark::State& state) {
  const auto& f = frames();
  const double extent = static_cast<double>(state.range(0));
  Grid grid(GridGeometry::covering(-0.5, -0.5, extent + 0.5, extent + 0.5, 0.02), OccupancyRule{});
  ObstaclesSchema obstacles;
  std::vector<std::vector<Vec2>> hits;  // each frame's returns in world coordinates
  for (const Perception& p : f) {
    obstacles.update(p.laser);
    const double c = std::cos(p.pose.theta), s = std::sin(p.pose.theta);
    auto& h = hits.emplace_back();
    for (const ObstacleReturn& r : obstacles.returns())
      h.push_back({p.pose.x + c * r.x() - s * r.y(), p.pose.y + s * r.x() + c * r.y()});
  }
  Tick tick = 0;
  for (; tick < f.size(); ++tick) {  // warm up: every tile the frames reach is allocated
    grid.begin_cycle(tick + 1);
    for (const Vec2& p : hits[tick]) grid.hit(p);
    grid.clear_changes();
  }
  for (auto _ : state) {
    ++tick;
    grid.begin_cycle(tick);
    for (const Vec2& p : hits[tick % hits.size()]) grid.hit(p);
    if (tick % 5 == 0) grid.clear_changes();  // as the node does after each increment
  }
}
void BM_MapCycleTiled(benchmark::State& state) { map_cycles<OccupancyGrid>(state); }
BENCHMARK(BM_MapCycleTiled)->Arg(20)->Arg(200);
void BM_MapCycleDenseReference(benchmark::State& state) { map_cycles<test::DenseOccupancyGrid>(state); }
BENCHMARK(BM_MapCycleDenseReference)->Arg(20)->Arg(200);

}  // namespace
}  // namespace usar::controller

int main(int argc, char** argv) {
  return usar::bench::run_benchmarks(
      argc, argv, "controller_tick_bench",
      {{"tick_over_explore_behaviour", "BM_ControlTickAutonomous", "BM_BaselineExploreBehaviourOnly"},
       {"weighted_over_autonomous", "BM_ControlTickWeightedWithOperator", "BM_ControlTickAutonomous"},
       {"map_tiled_over_dense_20m", "BM_MapCycleTiled/20", "BM_MapCycleDenseReference/20"},
       {"map_tiled_over_dense_200m", "BM_MapCycleTiled/200", "BM_MapCycleDenseReference/200"}});
}
