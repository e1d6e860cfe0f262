#pragma once

#include <cmath>
#include <string>

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// stuck (thesis 4.7.4): the robot is commanded to move (speed above
/// `min_speed`) but its position moved less than `tolerance_m` since
/// `lookback_cycles` ago. Turning in place is not "moving" here: the
/// commanded linear speed is what counts.
class StuckRecogniser final : public Recogniser {
 public:
  explicit StuckRecogniser(const ParamSet& p)
      : tolerance_(p.get_or("tolerance_m", 0.02)),
        lookback_(static_cast<std::size_t>(p.get_or("lookback_cycles", 4))),
        min_speed_(p.get_or("min_speed", 0.02)) {}

  Verdict evaluate(const PerceptionMemory& m) const override {
    Verdict v;
    if (m.size() <= lookback_) return v;
    // Commanded to move in every cycle of the window.
    double commanded = 1e9;
    for (std::size_t i = 0; i <= lookback_; ++i) {
      const MemoryCycle& c = m.ago(i);
      if (!c.has_command && i > 0) return v;
      if (c.has_command) commanded = std::min(commanded, std::abs(c.commanded.linear));
    }
    if (commanded == 1e9 || commanded <= min_speed_) return v;
    const double moved = (m.newest().pose.position() - m.ago(lookback_).pose.position()).norm();
    if (moved >= tolerance_) return v;
    v.active = true;
    v.message = "stuck: commanded at " + format_number(commanded) + " m/s but moved " + format_number(moved * 100) +
                " cm in " + std::to_string(lookback_) + " cycles; guide it out with waypoints or the joystick";
    v.evidence = {{"commanded_speed", commanded}, {"moved_m", moved}, {"lookback_cycles", static_cast<double>(lookback_)}};
    return v;
  }

 private:
  double tolerance_;
  std::size_t lookback_;
  double min_speed_;
};

}  // namespace usar::intervention
