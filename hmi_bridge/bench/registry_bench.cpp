// The victim registry's merge of one robot's candidates (VictimRegistry::on_candidates, once per
// robot per candidates sample in the bridge) at 10, 1,000 and 10,000 records, indexed by a grid,
// against the linear scan it replaced (kept as the test reference, hmi_bridge/tests/
// linear_victim_registry.h), in the same run. Records 2 m apart over a square arena; each batch is
// 8 candidates re-sighting known victims (offsets of +-0.1 m), the steady state of a mission.
//
//   build/bench/bridge_registry_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// After Google Benchmark's table it prints the ratios to the same-run baselines and the
// bridge_registry_bench-result line (bench/support/gbench.h).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "bench/support/gbench.h"
#include "hmi_bridge/core/victim_registry.h"
#include "hmi_bridge/tests/linear_victim_registry.h"

namespace usar::bridge {
namespace {

constexpr double kSpacingM = 2.0;
constexpr int kCandidatesPerBatch = 8;

std::vector<Vec2> victim_positions(int n) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<Vec2> out;
  for (int i = 0; i < n; ++i) out.emplace_back(kSpacingM * (i % side), kSpacingM * (i / side));
  return out;
}

template <class Registry>
void merge_batches(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Vec2> victims = victim_positions(n);
  Registry registry(0.5);
  std::vector<Candidate> all;
  for (const Vec2& v : victims) all.push_back({v, VictimLabel::kUnknown});
  registry.on_candidates("robot_1", all, SimTime::from_seconds(0));
  std::vector<Candidate> batch(kCandidatesPerBatch);
  std::uint64_t k = 0;
  for (auto _ : state) {
    for (int i = 0; i < kCandidatesPerBatch; ++i, ++k) {
      const Vec2& v = victims[(k * 7919) % victims.size()];
      const double off = (k % 2 == 0) ? 0.1 : -0.1;
      batch[static_cast<std::size_t>(i)] = {Vec2(v.x() + off, v.y() - off), VictimLabel::kUnknown};
    }
    benchmark::DoNotOptimize(registry.on_candidates("robot_2", batch, SimTime::from_seconds(1)));
  }
  if (static_cast<int>(registry.records().size()) != n) state.SkipWithError("a re-sighting made a new record");
}

void BM_RegistryMergeIndexed(benchmark::State& state) { merge_batches<VictimRegistry>(state); }
BENCHMARK(BM_RegistryMergeIndexed)->Arg(10)->Arg(1000)->Arg(10000);
void BM_RegistryMergeLinearReference(benchmark::State& state) { merge_batches<test::LinearVictimRegistry>(state); }
BENCHMARK(BM_RegistryMergeLinearReference)->Arg(10)->Arg(1000)->Arg(10000);

}  // namespace
}  // namespace usar::bridge

int main(int argc, char** argv) {
  return usar::bench::run_benchmarks(
      argc, argv, "bridge_registry_bench",
      {{"indexed_over_linear_10", "BM_RegistryMergeIndexed/10", "BM_RegistryMergeLinearReference/10"},
       {"indexed_over_linear_1000", "BM_RegistryMergeIndexed/1000", "BM_RegistryMergeLinearReference/1000"},
       {"indexed_over_linear_10000", "BM_RegistryMergeIndexed/10000", "BM_RegistryMergeLinearReference/10000"}});
}
