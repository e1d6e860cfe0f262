// What one perception cycle costs the intervention service: every robot's
// frame and command through all default recognisers, versus the thesis's
// three (stuck, confused, victim_spotted) as the baseline in the same run.
//   build/bench/intervention_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "intervention/core/intervention_service.h"
#include "intervention/core/recogniser_types.h"

namespace usar::intervention {
namespace {

InterventionConfig config(bool thesis_only) {
  InterventionConfig c;
  c.recognisers = default_recognisers();
  for (auto& r : c.recognisers)
    if (thesis_only && r.type != "stuck" && r.type != "confused" && r.type != "victim_spotted") r.enabled = false;
  return c;
}

void run_cycles(benchmark::State& state, bool thesis_only) {
  const int robots = static_cast<int>(state.range(0));
  InterventionService s(config(thesis_only), nullptr);
  std::vector<std::string> ids;
  for (int i = 0; i < robots; ++i) ids.push_back("robot_" + std::to_string(i + 1));
  ServiceOutput out;
  Tick tick = 0;
  FrameInput f;
  f.fiducials = {3};
  ObjectOfInterest o;
  o.position = Vec2(1, 1);
  o.range = 2.0;
  for (auto _ : state) {
    for (int i = 0; i < robots; ++i) {
      f.robot_id = ids[static_cast<std::size_t>(i)];
      f.tick = tick;
      f.stamp = SimTime::from_seconds(static_cast<double>(tick) * 0.1);
      f.pose = Pose2D{static_cast<double>(i), 0.01 * static_cast<double>(tick % 50), 0.0};
      f.linear = 0.1;
      s.on_frame(f, out);
      s.on_candidates({f.robot_id, tick, {o}}, out);
      s.on_status({f.robot_id, "w", tick, f.stamp, ControlMode::kAutonomous, -1}, out);
      s.on_command({f.robot_id, tick, Velocity{0.1, 0.0}}, out);
      out.clear();
    }
    ++tick;
  }
  state.SetItemsProcessed(state.iterations() * robots);
  state.counters["robot_cycles_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * robots),
                                                            benchmark::Counter::kIsRate);
}

void BM_CycleThesisRecognisers(benchmark::State& state) { run_cycles(state, true); }
void BM_CycleAllRecognisers(benchmark::State& state) { run_cycles(state, false); }

BENCHMARK(BM_CycleThesisRecognisers)->Arg(10)->Arg(1000);
BENCHMARK(BM_CycleAllRecognisers)->Arg(10)->Arg(1000);

}  // namespace
}  // namespace usar::intervention

BENCHMARK_MAIN();
