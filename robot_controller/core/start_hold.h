#pragma once

#include <chrono>
#include <optional>

#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// Lockstep start: tick-0 frames a robot leaves unanswered while the arena is unknown (the sim
/// republishes tick 0 every 0.5 s until answered, so this is ~10 s) before running without it.
inline constexpr int kArenaWaitFrames = 20;

/// Lockstep start, one robot: its tick 0 waits for the arena (WorldInfo, transient-local, so
/// possibly delivered after the first frames), which sizes the map; answering tick 0 without it
/// would make the run depend on delivery order.
class ArenaWait {
 public:
  /// Whether a tick-0 frame stays unanswered: the arena is unknown and fewer than
  /// kArenaWaitFrames tick-0 frames came (`new_frame`: one just arrived, and is counted).
  bool holds(bool arena_known, bool new_frame) {
    if (arena_known) return false;
    if (new_frame) ++frames_;
    return frames_ < kArenaWaitFrames;
  }

 private:
  int frames_ = 0;
};

/// Lockstep start, the whole process (controller.publish.lockstep_wait_for_bridge): tick 0
/// waits for the bridge. One that created its candidates reader after the first candidates went
/// out missed them, and its registry decisions then lagged until the registry wait timed out, so
/// that run differed from the others. Its progress writer is created after that reader; the
/// candidates are durable in lockstep, so once it is here the reader gets every batch. Waited for
/// at most kLockstepStartWaitS (wall seconds) from the first time asked, then never again.
class BridgeWait {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Verdict {
    kHold,    ///< tick 0 stays unanswered
    kGo,      ///< answer it (the bridge is here, the wait is off or was given up before)
    kGaveUp,  ///< answer it: the wait ran out just now (the run is not reproducible tick for tick)
  };

  explicit BridgeWait(bool enabled) : enabled_(enabled) {}
  /// The verdict at wall time `now`; `bridge_here`: the bridge's progress writer has matched.
  Verdict holds(bool bridge_here, Clock::time_point now) {
    if (!enabled_ || bridge_here || given_up_) return Verdict::kGo;
    if (!since_) since_ = now;
    if (std::chrono::duration<double>(now - *since_).count() < kLockstepStartWaitS) return Verdict::kHold;
    given_up_ = true;
    return Verdict::kGaveUp;
  }

 private:
  bool enabled_;
  std::optional<Clock::time_point> since_;
  bool given_up_ = false;
};

}  // namespace usar::controller
