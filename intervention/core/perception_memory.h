#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/perception.h"
#include "common/core/sim_time.h"

namespace usar::intervention {

/// One cycle of what the intervention service knows about a robot: its
/// perceptions (pose, fiducials) and the command it sent for that cycle.
struct MemoryCycle {
  Tick tick = 0;
  SimTime stamp;
  Pose2D pose;
  Velocity commanded;            ///< the controller's command answering this tick
  bool has_command = false;
  std::vector<std::uint32_t> fiducials;  ///< landmark ids sensed this cycle
};

/// The last N cycles of one robot (thesis 4.7.4: five by default), newest last.
class PerceptionMemory {
 public:
  explicit PerceptionMemory(std::size_t depth = 5) : depth_(depth) {}

  /// Appends a new cycle, dropping the oldest beyond the depth.
  void push(MemoryCycle c) {
    cycles_.push_back(std::move(c));
    while (cycles_.size() > depth_) cycles_.pop_front();
  }
  /// The newest cycle's command (commands arrive after the frame they answer).
  void set_command(Tick tick, const Velocity& v) {
    for (auto it = cycles_.rbegin(); it != cycles_.rend(); ++it)
      if (it->tick == tick) {
        it->commanded = v;
        it->has_command = true;
        return;
      }
  }
  std::size_t size() const { return cycles_.size(); }
  std::size_t depth() const { return depth_; }
  bool empty() const { return cycles_.empty(); }
  /// i = 0 is the newest cycle, i = 1 the one before, ...
  const MemoryCycle& ago(std::size_t i) const { return cycles_[cycles_.size() - 1 - i]; }
  const MemoryCycle& newest() const { return cycles_.back(); }

 private:
  std::size_t depth_;
  std::deque<MemoryCycle> cycles_;
};

}  // namespace usar::intervention
