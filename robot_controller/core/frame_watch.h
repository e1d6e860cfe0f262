#pragma once

#include <chrono>
#include <string>

#include "common/core/sim_time.h"
#include "robot_controller/core/controller.h"

namespace usar::controller {

/// How a robot's sensor frame relates to the last tick it answered.
enum class FrameOrder {
  kNext,    ///< a tick it has not answered: run it
  kRepeat,  ///< the tick it answered last (lockstep start-up republishes it): answer it again
  kNewRun,  ///< an earlier tick: a new simulation run, the robot starts afresh
};

/// The order of a frame for `tick`; `has_tick`: the robot answered one already, `last` the latest.
inline FrameOrder frame_order(bool has_tick, Tick last, Tick tick) {
  if (!has_tick || tick > last) return FrameOrder::kNext;
  return tick == last ? FrameOrder::kRepeat : FrameOrder::kNewRun;
}

/// Real time only: one robot's watch over its sensor frames (controller.sensor_timeout_s). A robot
/// whose frames stopped gets an explicit zero command and a status that says why, repeated every
/// kRepeat while it lasts. No middleware; called in the control loop (never throws).
class StaleWatch {
 public:
  using Clock = std::chrono::steady_clock;
  /// How often a stale robot's stop is published again (wall time).
  static constexpr std::chrono::milliseconds kRepeat{100};

  enum class Verdict {
    kFresh,      ///< the last frame is younger than the timeout: nothing to do
    kQuiet,      ///< stale, and its stop went out less than kRepeat ago
    kFirstStop,  ///< stale just now: publish the stop (and say so once)
    kStop,       ///< still stale: publish the stop again
  };

  /// A frame arrived at wall time `now`. Returns whether the robot was stale (its frames are back).
  bool frame(Clock::time_point now) {
    last_frame_ = now;
    const bool was = stale_;
    stale_ = false;
    return was;
  }
  /// Sim seconds since the last frame at wall time `now`, the sim running `speed` times real time.
  double age(Clock::time_point now, double speed) const {
    return std::chrono::duration<double>(now - last_frame_).count() * speed;
  }
  /// Whether to publish a stop at wall time `now` for a last frame `age_s` sim seconds old
  /// (`timeout_s`: controller.sensor_timeout_s). A stop verdict counts as published.
  Verdict check(double age_s, double timeout_s, Clock::time_point now);

 private:
  Clock::time_point last_frame_ = Clock::now();
  bool stale_ = false;
  Clock::time_point last_stop_;
};

/// The output a stale robot publishes: its last one with a zero command, no blend, no evaluator
/// notes and a stop reason that names the age, the timeout and (`deadline_missed`) the DDS deadline.
TickOutput stale_stop(TickOutput last, double age_s, double timeout_s, bool deadline_missed);

}  // namespace usar::controller
