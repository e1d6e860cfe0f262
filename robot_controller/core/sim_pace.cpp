#include "robot_controller/core/sim_pace.h"

#include <algorithm>

namespace usar::controller {

SimPace::SimPace(double nominal_speed) : nominal_(nominal_speed > 0 ? nominal_speed : 1.0), rate_(nominal_) {}

void SimPace::frame(SimTime stamp, Clock::time_point now) {
  if (!anchored_ || stamp < anchor_stamp_) {  // the first frame, or a new simulation run
    anchored_ = true;
    anchor_stamp_ = newest_stamp_ = stamp;
    anchor_wall_ = now;
    rate_ = nominal_;
    return;
  }
  newest_stamp_ = std::max(newest_stamp_, stamp);
  const double wall_s = std::chrono::duration<double>(now - anchor_wall_).count();
  if (now - anchor_wall_ < kWindow || wall_s <= 0) return;
  const double measured = (newest_stamp_ - anchor_stamp_).seconds() / wall_s;
  rate_ = std::clamp(measured, kMinFraction * nominal_, nominal_);
  anchor_stamp_ = newest_stamp_;
  anchor_wall_ = now;
}

}  // namespace usar::controller
