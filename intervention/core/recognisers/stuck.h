#pragma once

#include <algorithm>

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// stuck (thesis 3.4.1, 4.7.4): the robot is commanded to move but its
/// position is the same as `lookback_cycles` ago.
///
/// "Commanded to move" means every command that drove the robot over the
/// window (the ones answering the cycles from `lookback_cycles` ago up to the
/// previous one) asks for a linear speed above `min_speed`, the newest command
/// (if it has arrived) too, and those commands, integrated as a unicycle,
/// would have displaced the robot by at least `min_expected_m`. Slow commands
/// ask for less than that in `lookback_cycles`: the window then grows, up to
/// `max_lookback_cycles`, until they ask for enough (a robot creeping at
/// 3 cm/s into a wall is judged over 1.4 s instead of 0.4 s). "The same
/// position" means it made less than `tolerance_m` of progress in the
/// direction the commands would have taken it: a robot pivoting or sliding
/// sideways against an obstacle moves its centre but makes no progress (its
/// odometry shows it), and is stuck. Odometry that reports forward motion
/// (mean |speed| over the last `lookback_cycles` above `max_measured_speed`)
/// is evidence of movement and vetoes the verdict: a robot still slowing down
/// from the opposite direction has made no progress yet but is not stuck.
/// A robot turning in place
/// (no linear speed) or creeping slower than the tolerance can resolve is
/// therefore never stuck; the alert's hysteresis (raise_after_cycles) is the
/// minimum duration that keeps contact jitter from flapping it.
class StuckRecogniser final : public Recogniser {
 public:
  static RecogniserTypeInfo type_info();
  explicit StuckRecogniser(const ParamSet& p);

  Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const override;
  std::size_t cycles_needed() const override { return std::max(lookback_, max_lookback_) + 1; }

 private:
  double tolerance_;
  std::size_t lookback_;
  std::size_t max_lookback_;
  double min_speed_;
  double min_expected_;
  double max_measured_speed_;
};

/// Displacement (world frame, m) a unicycle starting at `start` would cover
/// driving each (velocity, duration s) segment in turn: exact arcs, not a
/// straight-line guess.
Vec2 unicycle_displacement(const Pose2D& start, const std::vector<std::pair<Velocity, double>>& segments);

}  // namespace usar::intervention
