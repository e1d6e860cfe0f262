#include "intervention/core/recognisers/stuck.h"

#include <cmath>
#include <limits>

namespace usar::intervention {

RecogniserTypeInfo StuckRecogniser::type_info() {
  RecogniserTypeInfo t;
  t.type = "stuck";
  t.description =
      "Commanded to move (linear speed above `min_speed`, enough to cover `min_expected_m`) but less than "
      "`tolerance_m` of progress the way the commands lead since `lookback_cycles` ago (thesis 4.7.4). Turning in "
      "place is not moving.";
  t.default_severity = Severity::kWarning;
  t.default_raise_after = 3;
  t.default_clear_after = 5;
  t.params = {
      {"tolerance_m", 0.01, 0.0, 1.0, "m", "progress smaller than this over the window counts as none"},
      {"lookback_cycles", 4.0, 1.0, 100.0, "cycles", "compare the position with the one this many cycles ago", true},
      {"max_lookback_cycles", 20.0, 1.0, 1000.0, "cycles",
       "slow commands are judged over a longer window, up to this many cycles", true},
      {"min_speed", 0.02, 0.0, 10.0, "m/s", "every command in the window asks for more linear speed than this"},
      {"min_expected_m", 0.04, 0.0, 10.0, "m",
       "the commands must ask for at least this displacement over the window (so slow creeping is not judged)"},
      {"max_measured_speed", 0.02, 0.0, 10.0, "m/s",
       "odometry forward speed (mean over lookback_cycles) above this is evidence of movement"},
  };
  return t;
}

StuckRecogniser::StuckRecogniser(const ParamSet& p)
    : tolerance_(p.get_or("tolerance_m", 0.01)),
      lookback_(static_cast<std::size_t>(p.get_or("lookback_cycles", 4))),
      max_lookback_(static_cast<std::size_t>(p.get_or("max_lookback_cycles", 20))),
      min_speed_(p.get_or("min_speed", 0.02)),
      min_expected_(p.get_or("min_expected_m", 0.04)),
      max_measured_speed_(p.get_or("max_measured_speed", 0.02)) {}

Vec2 unicycle_displacement(const Pose2D& start, const std::vector<std::pair<Velocity, double>>& segments) {
  double x = 0.0, y = 0.0, th = start.theta;
  for (const auto& [v, dt] : segments) {
    if (std::abs(v.angular) < 1e-9) {
      x += v.linear * dt * std::cos(th);
      y += v.linear * dt * std::sin(th);
    } else {
      const double r = v.linear / v.angular;
      const double th2 = th + v.angular * dt;
      x += r * (std::sin(th2) - std::sin(th));
      y -= r * (std::cos(th2) - std::cos(th));
      th = th2;
    }
  }
  return {x, y};
}

Verdict StuckRecogniser::evaluate(const PerceptionMemory& m, const SharedKnowledge&) const {
  Verdict v;
  Verdict unknown;
  unknown.undetermined = true;
  if (m.size() <= lookback_) return unknown;
  const MemoryCycle& now = m.newest();
  if (now.has_command && std::abs(now.commanded.linear) <= min_speed_) return v;  // stopped asking
  if (!is_finite(now.pose)) return unknown;
  // The commands answering cycles L .. 1 drove the robot from ago(L) to now.
  // Grow L from lookback_ until they ask for at least min_expected_ of travel.
  const std::size_t longest = std::min(std::max(lookback_, max_lookback_), m.size() - 1);
  double slowest = std::numeric_limits<double>::infinity();
  std::vector<std::pair<Velocity, double>> segments;  // oldest first
  segments.reserve(longest);
  std::size_t window_cycles = 0;
  Vec2 expected_vec = Vec2::Zero();
  for (std::size_t l = 1; l <= longest; ++l) {
    const MemoryCycle& c = m.ago(l);
    if (!c.has_command || !std::isfinite(c.commanded.linear) || !std::isfinite(c.commanded.angular)) return unknown;
    const double speed = std::abs(c.commanded.linear);
    if (speed <= min_speed_) return v;
    const double dt = (m.ago(l - 1).stamp - c.stamp).seconds();
    if (!(dt > 0.0)) return unknown;  // stamps out of order: no judgement
    slowest = std::min(slowest, speed);
    segments.insert(segments.begin(), {c.commanded, dt});
    if (l < lookback_) continue;
    if (!is_finite(c.pose)) return unknown;
    expected_vec = unicycle_displacement(c.pose, segments);
    if (expected_vec.norm() >= min_expected_) {
      window_cycles = l;
      break;
    }
  }
  if (window_cycles == 0) {
    // The commands never asked for a measurable move: over the longest window
    // that is a verdict (creeping is not stuck); with less memory than that, not yet.
    return longest < std::max(lookback_, max_lookback_) ? unknown : v;
  }
  const MemoryCycle& then = m.ago(window_cycles);
  const double expected = expected_vec.norm();
  const Vec2 actual = now.pose.position() - then.pose.position();
  const double moved = actual.norm();
  const double progress = actual.dot(expected_vec) / expected;  // along the way the commands lead
  if (progress >= tolerance_) return v;
  double measured = 0.0;
  for (std::size_t i = 0; i < lookback_; ++i) measured += std::abs(m.ago(i).measured_linear);
  measured /= static_cast<double>(lookback_);
  if (std::isnan(measured)) return unknown;
  if (!(measured <= max_measured_speed_)) return v;  // odometry says it is moving
  const double window = (now.stamp - then.stamp).seconds();
  v.active = true;
  auto cm = [](double metres) { return format_number(std::round(metres * 1000) / 10); };
  v.message = m.robot_id() + " is stuck: commanded at " + format_number(std::round(slowest * 100) / 100) +
              " m/s it should have moved " + cm(expected) + " cm in the last " +
              format_number(std::round(window * 10) / 10) + " s, but made " + cm(std::max(0.0, progress)) +
              " cm of progress; back it out with the joystick or give it a waypoint behind it";
  v.evidence = {{"commanded_mps", slowest},
                {"expected_m", expected},
                {"progress_m", progress},
                {"moved_m", moved},
                {"odometry_speed_mps", measured},
                {"window_s", window},
                {"x_m", now.pose.x},
                {"y_m", now.pose.y}};
  return v;
}

}  // namespace usar::intervention
