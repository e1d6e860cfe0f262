#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::sim {

/// The sensor-to-command loop as the sim sees it (`./usar bench loop`): each robot's sensor
/// frame of tick k, written at t0, is paired with the first velocity command that answers k
/// (VelocityCommand_.tick), read at t1; the loop's latency is t1 - t0. Plain data, one owner:
/// the caller serialises frame_written() and command_read() (they run on different threads).
class LoopProbe {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;

  /// One frame answered: robot index, tick, frame written -> command read in microseconds.
  struct Sample {
    std::size_t robot;
    Tick tick;
    double latency_us;
  };

  /// `robots` robots; each robot's last `ticks_kept` (>= 1) frames can still be answered.
  LoopProbe(std::size_t robots, std::size_t ticks_kept = 16);

  /// The sim wrote robot `robot`'s frame of tick `tick` at `at`. A repeat of a tick already
  /// written (the lockstep start republishes tick 0) keeps the first write's time.
  void frame_written(std::size_t robot, Tick tick, TimePoint at);

  /// The sim read robot `robot`'s command answering `tick` at `at`. True if it is the first
  /// answer of a kept frame (a sample is added); false for a repeat answer, a tick not written
  /// or no longer kept, or an unknown robot (counted in unpaired_commands()).
  bool command_read(std::size_t robot, Tick tick, TimePoint at);

  const std::vector<Sample>& samples() const { return samples_; }
  /// Frames that left the kept window without an answer.
  std::uint64_t unanswered_frames() const { return unanswered_frames_; }
  /// Commands that answered no kept, unanswered frame (repeats, e.g. the safe-stop's zero commands).
  std::uint64_t unpaired_commands() const { return unpaired_commands_; }

  /// Writes `robot,tick,latency_us` lines after a header line (the bench reads them).
  void write_csv(std::ostream& out) const;

 private:
  struct Slot {
    bool written = false;
    bool answered = false;
    Tick tick = 0;
    TimePoint at{};
  };
  std::size_t ticks_kept_;
  std::vector<Slot> slots_;  ///< robot * ticks_kept_ + tick % ticks_kept_
  std::vector<Sample> samples_;
  std::uint64_t unanswered_frames_ = 0;
  std::uint64_t unpaired_commands_ = 0;
};

}  // namespace usar::sim
