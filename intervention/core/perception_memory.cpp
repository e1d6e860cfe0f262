#include "intervention/core/perception_memory.h"

namespace usar::intervention {

void LandmarkLog::record(std::uint32_t id, SimTime t) {
  Landmark& l = landmarks_[id];
  if (!l.runs.empty() && t >= l.runs.back().last && t - l.runs.back().last <= kRunGap) {
    l.runs.back().last = t;
    return;
  }
  if (!l.runs.empty() && t < l.runs.back().last) return;  // out of order: already covered
  l.runs.push_back({t, t});
  while (l.runs.size() > kMaxRuns) {
    l.runs.pop_front();
    ++l.dropped_runs;
  }
}

PerceptionMemory::PerceptionMemory(std::string robot_id, std::size_t depth)
    : robot_id_(std::move(robot_id)), depth_(depth == 0 ? 1 : depth) {}

void PerceptionMemory::push(MemoryCycle c) {
  if (!seen_) {
    seen_ = true;
    first_seen_ = c.stamp;
  }
  for (std::uint32_t id : c.fiducials) landmarks_.record(id, c.stamp);
  cycles_.push_back(std::move(c));
  while (cycles_.size() > depth_) cycles_.pop_front();
}

bool PerceptionMemory::set_command(Tick tick, const Velocity& v) {
  for (auto it = cycles_.rbegin(); it != cycles_.rend(); ++it) {
    if (it->tick == tick) {
      it->commanded = v;
      it->has_command = true;
      return true;
    }
    if (it->tick < tick) return false;
  }
  return false;
}

}  // namespace usar::intervention
