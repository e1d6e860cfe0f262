#include "hmi_bridge/core/periodic_schedule.h"

#include <algorithm>

namespace usar::bridge {

PeriodicWork periodic_work(std::uint64_t iteration, double fleet_rate_hz) {
  const int fleet_every = std::max(1, static_cast<int>(kPeriodicRateHz / fleet_rate_hz));
  PeriodicWork w;
  w.fleet = iteration % static_cast<std::uint64_t>(fleet_every) == 0;
  w.interactions = iteration % 10 == 0;
  w.scene = iteration % 4 == 0;
  w.tf = iteration % 2 == 0;
  w.time = iteration % 2 == 0;
  w.merged_map = iteration % 4 == 0;
  w.map_image = w.merged_map && iteration % 20 == 0;
  return w;
}

IterationRange lockstep_iterations(double sim_s, std::uint64_t done) {
  constexpr std::uint64_t kMaxCatchUp = 20;  // 1 s of sim time
  const auto target = static_cast<std::uint64_t>(std::max(0.0, sim_s) / kPeriodicStepS + 1e-6);
  if (target > done + kMaxCatchUp) done = target - kMaxCatchUp;
  return {done, std::max(done, target)};
}

PeriodicPass periodic_pass(bool sim_paced, double sim_s, std::uint64_t done) {
  PeriodicPass p;
  p.iterations = sim_paced ? lockstep_iterations(sim_s, done) : IterationRange{done, done + 1};
  return p;
}

bool full_snapshot_due(std::chrono::steady_clock::duration since_last, double snapshot_period_s) {
  return std::chrono::duration<double>(since_last).count() >= snapshot_period_s;
}

bool report_stale_release(std::uint64_t count) { return count == 1 || count % 100 == 0; }

}  // namespace usar::bridge
