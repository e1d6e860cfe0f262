#include "bench/fleet/core/fleet_plan.h"

#include <algorithm>
#include <cmath>

#include "bench/support/memory_guard.h"

namespace usar::bench::fleet {

FleetPlan plan_fleet(int robots, int robots_per_process) {
  FleetPlan p;
  p.robots = std::max(1, robots);
  const int processes = std::min(p.robots, 4);
  p.robots_per_process = robots_per_process > 0 ? robots_per_process : (p.robots + processes - 1) / processes;
  p.controller_processes = (p.robots + p.robots_per_process - 1) / p.robots_per_process;
  p.arena_m = std::max(20, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(p.robots)) * 6.0)));
  const double area_ratio = static_cast<double>(p.arena_m) * p.arena_m / 400.0;
  p.real_victims = static_cast<int>(std::lround(10.0 * area_ratio));
  p.negative_victims = static_cast<int>(std::lround(5.0 * area_ratio));
  p.expected_rss_bytes = usar::bench::expected_rss(p.robots, p.controller_processes, kRssFixed);
  return p;
}

std::string memory_refusal(const FleetPlan& plan, std::uint64_t available_bytes) {
  return usar::bench::memory_refusal(std::to_string(plan.robots) + " robots", plan.expected_rss_bytes,
                                     "3 MiB per robot, 60 MiB per controller process, 400 MiB for the rest",
                                     available_bytes, "use fewer robots");
}

std::vector<std::string> plan_overrides(const FleetPlan& plan) {
  const std::string side = std::to_string(plan.arena_m);
  return {"world.robots=" + std::to_string(plan.robots),
          "world.generator.width_m=" + side,
          "world.generator.height_m=" + side,
          "world.generator.real_victims=" + std::to_string(plan.real_victims),
          "world.generator.negative_victims=" + std::to_string(plan.negative_victims),
          "controller.robots_per_process=" + std::to_string(plan.robots_per_process)};
}

}  // namespace usar::bench::fleet
