#pragma once

#include <chrono>

#include "common/core/sim_time.h"

namespace usar::controller {

/// Real time only: how fast the sim actually runs, measured from the sensor frames a controller
/// process receives (their stamps in sim time, their arrival in wall time). The stale-sensor
/// watch turns a frame's wall age into sim seconds with it, so a sim that runs slower than real
/// time (every robot's frames late alike: an overloaded machine, 1,000 robots) is not taken for
/// stale sensors, and its robots are not stopped between two of its ticks. A sim that stops
/// while it ran slowly is still noticed, after sensor_timeout_s / rate() of wall time (at most
/// 1 / kMinFraction times the nominal wait). No middleware; called in the control loop (never
/// throws, never allocates).
class SimPace {
 public:
  using Clock = std::chrono::steady_clock;
  /// The wall time over which the rate is measured.
  static constexpr std::chrono::milliseconds kWindow{2000};
  /// The rate is never taken below this fraction of the nominal speed.
  static constexpr double kMinFraction = 0.05;

  /// `nominal_speed`: sim.clock.speed (sim seconds per wall second the sim aims at).
  explicit SimPace(double nominal_speed);

  /// A frame stamped `stamp` (any robot of the process) arrived at wall time `now`.
  void frame(SimTime stamp, Clock::time_point now);
  /// Sim seconds per wall second over the last complete window: the nominal speed until a
  /// window is complete, never above it, never below kMinFraction of it.
  double rate() const { return rate_; }

 private:
  double nominal_;
  double rate_;
  bool anchored_ = false;
  SimTime anchor_stamp_, newest_stamp_;
  Clock::time_point anchor_wall_;
};

}  // namespace usar::controller
