#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/support/memory_guard.h"

namespace usar::bench::fleet {

/// The world and process layout `./usar bench fleet --robots N` runs.
struct FleetPlan {
  int robots = 3;
  int robots_per_process = 1;  ///< controller.robots_per_process
  int controller_processes = 3;
  int arena_m = 20;            ///< square arena side (world.generator.width_m = height_m)
  int real_victims = 10;       ///< scaled with the area from the default 10 per 20 m x 20 m
  int negative_victims = 5;    ///< 5 per 20 m x 20 m
  std::uint64_t expected_rss_bytes = 0;  ///< every process of the run, by the model below
};

/// Resident memory the model expects per robot and per controller process (bench/support's
/// model), and for the rest (sim, intervention, bridge with its merged map, launcher, this bench).
using usar::bench::kRssPerControllerProcess;
using usar::bench::kRssPerRobot;
inline constexpr std::uint64_t kRssFixed = 400ull << 20;

/// The plan for `robots` robots: arena side max(20, ceil(sqrt(N) * 6)) m (issue 20: 100 robots
/// in ~63 m, 1,000 in ~200 m), victims scaled with the area, controllers in
/// min(N, 4) processes unless `robots_per_process` > 0 says how many robots each holds.
FleetPlan plan_fleet(int robots, int robots_per_process = 0);

/// Empty if the plan's expected memory fits in bench::kMemoryPercent % of `available_bytes`
/// (MemAvailable; bench/support/memory_guard.h); else why not, with both figures.
std::string memory_refusal(const FleetPlan& plan, std::uint64_t available_bytes);

/// The profile overrides (`key=value`) that give the plan's world and layout.
std::vector<std::string> plan_overrides(const FleetPlan& plan);

}  // namespace usar::bench::fleet
