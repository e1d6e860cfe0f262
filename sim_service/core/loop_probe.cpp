#include "sim_service/core/loop_probe.h"

#include <algorithm>

namespace usar::sim {

LoopProbe::LoopProbe(std::size_t robots, std::size_t ticks_kept)
    : ticks_kept_(std::max<std::size_t>(1, ticks_kept)), slots_(robots * ticks_kept_) {}

void LoopProbe::frame_written(std::size_t robot, Tick tick, TimePoint at) {
  if (robot * ticks_kept_ >= slots_.size()) return;
  Slot& s = slots_[robot * ticks_kept_ + tick % ticks_kept_];
  if (s.written && s.tick == tick) return;  // a repeat keeps the first write's time
  if (s.written && !s.answered) ++unanswered_frames_;
  s = Slot{true, false, tick, at};
}

bool LoopProbe::command_read(std::size_t robot, Tick tick, TimePoint at) {
  if (robot * ticks_kept_ >= slots_.size()) {
    ++unpaired_commands_;
    return false;
  }
  Slot& s = slots_[robot * ticks_kept_ + tick % ticks_kept_];
  if (!s.written || s.tick != tick || s.answered) {
    ++unpaired_commands_;
    return false;
  }
  s.answered = true;
  samples_.push_back({robot, tick, std::chrono::duration<double, std::micro>(at - s.at).count()});
  return true;
}

void LoopProbe::write_csv(std::ostream& out) const {
  out << "robot,tick,latency_us\n";
  for (const Sample& s : samples_) out << s.robot << ',' << s.tick << ',' << s.latency_us << '\n';
}

}  // namespace usar::sim
