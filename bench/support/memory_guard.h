#pragma once

#include <cstdint>
#include <string>

namespace usar::bench {

/// The share of MemAvailable a bench run may expect to use (the machine is shared: the rest is
/// left to everything else running on it).
inline constexpr int kMemoryPercent = 80;

/// The system's resident memory per robot in a controller process and per controller process
/// (docs/performance.md: 2.9 MB per robot with sparse maps), for the benches' estimates.
inline constexpr std::uint64_t kRssPerRobot = 3ull << 20;
inline constexpr std::uint64_t kRssPerControllerProcess = 60ull << 20;

/// The expected resident memory of `robots` robots in `controller_processes` controller
/// processes, plus `rest_bytes` for the other processes of the run, in bytes.
std::uint64_t expected_rss(int robots, int controller_processes, std::uint64_t rest_bytes);

/// Empty if `expected_bytes` (the run's estimated resident memory, by the model `model`
/// describes) is at most `percent` % of `available_bytes` (MemAvailable); else why the run is
/// refused, with the run, both figures in MiB, the share allowed and `advice`.
std::string memory_refusal(const std::string& run, std::uint64_t expected_bytes, const std::string& model,
                           std::uint64_t available_bytes, const std::string& advice, int percent = kMemoryPercent);

}  // namespace usar::bench
