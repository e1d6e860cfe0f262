#pragma once

#include <cstdint>

#include "common/core/perception.h"
#include "common/core/rng.h"
#include "common/core/sim_time.h"

namespace usar::trials {

/// A blind, deterministic stand-in for a controller when measuring alerts:
/// it drives a robot through random segments (cruise, creep, turn in place,
/// reverse, pause) of random length, ignoring its sensors, so robots drive
/// into obstacles, get wedged, and get out again by chance, and also do the
/// things that must not look stuck (turning in place, creeping, stopping).
class RandomDriver {
 public:
  enum class Segment { kCruise, kCreep, kTurnInPlace, kReverse, kPause };

  explicit RandomDriver(std::uint64_t seed, double max_linear = 0.5, double max_angular = 1.75)
      : rng_(seed), max_linear_(max_linear), max_angular_(max_angular) {}

  /// The command for the cycle at sim time `now` (call once per cycle, `now` non-decreasing).
  Velocity command(SimTime now) {
    if (!started_ || now >= until_) next_segment(now);
    return current_;
  }
  Segment segment() const { return segment_; }

 private:
  void next_segment(SimTime now) {
    started_ = true;
    const double r = rng_.uniform();
    double duration = 1.0;
    if (r < 0.45) {
      segment_ = Segment::kCruise;
      current_ = {rng_.uniform(0.15, max_linear_), rng_.uniform(-0.4, 0.4)};
      duration = rng_.uniform(2.0, 8.0);
    } else if (r < 0.55) {
      segment_ = Segment::kCreep;
      current_ = {rng_.uniform(0.03, 0.08), rng_.uniform(-0.2, 0.2)};
      duration = rng_.uniform(2.0, 5.0);
    } else if (r < 0.75) {
      segment_ = Segment::kTurnInPlace;
      current_ = {0.0, (rng_.uniform() < 0.5 ? -1.0 : 1.0) * rng_.uniform(0.5, max_angular_)};
      duration = rng_.uniform(1.0, 3.0);
    } else if (r < 0.9) {
      segment_ = Segment::kReverse;
      current_ = {-rng_.uniform(0.1, 0.3), rng_.uniform(-0.5, 0.5)};
      duration = rng_.uniform(1.0, 3.0);
    } else {
      segment_ = Segment::kPause;
      current_ = {0.0, 0.0};
      duration = rng_.uniform(0.5, 2.0);
    }
    until_ = now + SimTime::from_seconds(duration);
  }

  Rng rng_;
  double max_linear_;
  double max_angular_;
  bool started_ = false;
  SimTime until_;
  Segment segment_ = Segment::kPause;
  Velocity current_;
};

}  // namespace usar::trials
