#pragma once

#include <string>
#include <vector>

namespace usar::bench {

/// A figure of a Google Benchmark binary: one benchmark's CPU time over a baseline's, both
/// measured in the same run (by their names as printed, e.g. "BM_MapCycleTiled/20").
struct BaselineRatio {
  std::string key;  ///< its name in the result line
  std::string value, baseline;
};

/// main() of a Google Benchmark binary: runs the registered benchmarks as BENCHMARK_MAIN does
/// (the same flags and output), then prints each of `ratios` whose two benchmarks ran (CPU
/// time per iteration, the median over repetitions) and the "<bench>-result:" line with every
/// benchmark's median CPU time in ns and the ratios. Returns main's exit status.
int run_benchmarks(int argc, char** argv, const std::string& bench, const std::vector<BaselineRatio>& ratios);

}  // namespace usar::bench
