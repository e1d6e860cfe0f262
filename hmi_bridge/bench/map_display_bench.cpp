// One publish cycle of the bridge's merged map: one tick's map updates (3 robots, 720 hits each,
// grey re-hits around where they are plus a few new black cells) then one display() read, over a
// 20 x 20 m and a 63 x 63 m arena of the controllers' 2 cm cells (with their 0.5 m margins) of
// which 8 % are known (half black, half grey), at the bridge's three resolutions: 0.1 m (the
// Foxglove viz map), 0.2 m (the searched layer's look) and 0.02 m (the ROS map). The kept images
// (MergedMap::display) against the full rebuild they replaced (hmi_bridge/tests/rebuilt_display.h)
// in the same run; BM_MapApplyOnly is the updates alone (the part both share).
//
//   build/bench/bridge_map_display_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// After Google Benchmark's table it prints the ratios to the same-run baselines and the
// bridge_map_display_bench-result line (bench/support/gbench.h).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bench/support/gbench.h"
#include "common/core/rng.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/tests/rebuilt_display.h"

namespace usar::bridge {
namespace {

enum class Read { kNone, kKept, kRebuilt };

constexpr double kResolutions[] = {0.1, 0.2, 0.02};

void cycle(benchmark::State& state, Read read) {
  const double arena = static_cast<double>(state.range(0));
  const double resolution = kResolutions[state.range(1)];
  const GridGeometry g = GridGeometry::covering(-0.5, -0.5, arena + 0.5, arena + 0.5, 0.02);
  MergedMap map;
  Rng rng(7);
  std::vector<std::uint32_t> cells, grey_pool;
  std::vector<std::int8_t> values;
  const auto known = static_cast<std::size_t>(0.08 * static_cast<double>(g.cells()));
  for (std::size_t i = 0; i < known; ++i) {
    const auto c = static_cast<std::uint32_t>(rng.below(g.cells()));
    cells.push_back(c);
    const bool black = i % 2 == 0;
    values.push_back(static_cast<std::int8_t>(black ? 20 : 19));
    if (!black) grey_pool.push_back(c);
  }
  Tick tick = 1;
  map.apply(g, tick, cells, values);
  if (read == Read::kKept) benchmark::DoNotOptimize(map.display(tick, resolution));
  std::vector<std::uint32_t> changed;
  std::vector<std::int8_t> changed_values;
  for (auto _ : state) {
    ++tick;
    cells.clear();
    values.clear();
    for (int robot = 0; robot < 3; ++robot) {
      const std::size_t around = rng.below(grey_pool.size());
      for (int k = 0; k < 720; ++k) {
        cells.push_back(grey_pool[(around + rng.below(4000)) % grey_pool.size()]);
        values.push_back(static_cast<std::int8_t>(5 + rng.below(15)));
      }
      for (int k = 0; k < 5; ++k) {
        cells.push_back(static_cast<std::uint32_t>(rng.below(g.cells())));
        values.push_back(20);
      }
    }
    map.apply(g, tick, cells, values);
    map.take_changes(tick, changed, changed_values);  // the rt/usar/map/merged sample, every cycle
    if (read == Read::kKept) benchmark::DoNotOptimize(map.display(tick, resolution));
    if (read == Read::kRebuilt) benchmark::DoNotOptimize(test::rebuilt_display(map, tick, resolution));
  }
}

void BM_MapDisplayKept(benchmark::State& state) { cycle(state, Read::kKept); }
void BM_MapDisplayRebuilt(benchmark::State& state) { cycle(state, Read::kRebuilt); }
void BM_MapApplyOnly(benchmark::State& state) { cycle(state, Read::kNone); }
// Args: arena side (m), resolution (index into kResolutions: 0.1, 0.2, 0.02 m).
#define USAR_MAP_ARGS ->Args({20, 0})->Args({20, 1})->Args({20, 2})->Args({63, 0})->Args({63, 1})->Args({63, 2})
BENCHMARK(BM_MapDisplayKept) USAR_MAP_ARGS->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapDisplayRebuilt) USAR_MAP_ARGS->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MapApplyOnly)->Args({20, 0})->Args({63, 0})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace usar::bridge

int main(int argc, char** argv) {
  std::vector<usar::bench::BaselineRatio> ratios;
  for (const char* arena : {"20", "63"})
    for (const char* r : {"0", "1", "2"}) {
      const std::string args = std::string(arena) + "/" + r;
      ratios.push_back({"kept_over_rebuilt_" + args, "BM_MapDisplayKept/" + args,
                        "BM_MapDisplayRebuilt/" + args});
    }
  return usar::bench::run_benchmarks(argc, argv, "bridge_map_display_bench", ratios);
}
