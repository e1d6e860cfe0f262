#pragma once

#include <algorithm>
#include <cstdint>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// A producer's progress as it publishes it (RegistryProgress_, AlertProgress_): every record
/// it decided up to tick `through` was written before this, the last of them with its data
/// writer's RTPS sequence number `sequence` (0 = none yet).
struct Progress {
  Tick through = 0;
  std::uint64_t sequence = 0;
};

/// Whether every record one writer produced up to a tick has been received. Its process
/// publishes its Progress on another topic. Records of one writer arrive in the order they were
/// written, so once that progress and a record numbered `sequence` or later have arrived,
/// nothing decided by then is still on its way (the progress comes from another writer and may
/// overtake them). Used for the bridge's victim registry (the controllers, the intervention
/// service's TickSequencer, the operator's ViewCompleteness) and the intervention's alerts.
class ProgressGate {
 public:
  /// A record (or a disposal) with its writer's sequence number.
  void on_record(std::uint64_t sequence) { received_ = std::max(received_, sequence); }
  /// The producer's newest progress (its samples arrive in order): decided through
  /// `decided_through`, written up to `sequence`.
  void on_progress(Tick decided_through, std::uint64_t sequence) {
    has_progress_ = true;
    through_ = decided_through;
    needed_ = sequence;
  }
  void on_progress(const Progress& p) { on_progress(p.through, p.sequence); }
  /// True once every record decided at or before `tick` is here.
  bool complete_through(Tick tick) const { return has_progress_ && through_ >= tick && received_ >= needed_; }
  /// Records decided `delay` ticks before `tick` are used at `tick` (TickDelay): true unless the
  /// producer has reported and not every record decided through tick - delay is here. Nothing is
  /// waited for before `delay` ticks, nor before the producer reported at all (none there: tests,
  /// tools; or one that has not decided anything yet).
  bool covers_delayed(Tick tick, Tick delay) const {
    return tick < delay || !has_progress_ || complete_through(tick - delay);
  }
  bool has_progress() const { return has_progress_; }
  Tick decided_through() const { return through_; }
  std::uint64_t needed_sequence() const { return needed_; }
  std::uint64_t received_sequence() const { return received_; }
  /// A new run: forget its progress until the producer reports again (sequence numbers stay: they
  /// grow for as long as the producer's writer lives).
  void reset() {
    has_progress_ = false;
    through_ = 0;
  }

 private:
  bool has_progress_ = false;
  Tick through_ = 0;
  std::uint64_t needed_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace usar::lockstep
