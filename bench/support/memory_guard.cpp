#include "bench/support/memory_guard.h"

namespace usar::bench {

std::uint64_t expected_rss(int robots, int controller_processes, std::uint64_t rest_bytes) {
  return rest_bytes + kRssPerControllerProcess * static_cast<std::uint64_t>(controller_processes) +
         kRssPerRobot * static_cast<std::uint64_t>(robots);
}

std::string memory_refusal(const std::string& run, std::uint64_t expected_bytes, const std::string& model,
                           std::uint64_t available_bytes, const std::string& advice, int percent) {
  // In integers: expected <= available * percent / 100, without rounding at the boundary.
  if (expected_bytes * 100 <= available_bytes * static_cast<std::uint64_t>(percent)) return {};
  auto mib = [](std::uint64_t b) { return std::to_string(b >> 20) + " MiB"; };
  return run + " would need about " + mib(expected_bytes) + " resident (" + model + ") but only " +
         std::to_string(percent) + " % of the " + mib(available_bytes) +
         " available (MemAvailable in /proc/meminfo) may be used; " + advice;
}

}  // namespace usar::bench
