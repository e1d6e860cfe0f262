#include "robot_controller/core/drive.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

Velocity to_velocity(const ActionVector& v, const DriveConfig& cfg, bool reverse) {
  if (!v.is_finite() || v.is_zero()) return {};
  const double s = std::min(1.0, v.magnitude() / cfg.full_speed_magnitude);
  const double e = v.orientation();
  Velocity out;
  if (cfg.speed == DriveSpeed::kMagnitude && !reverse) {
    out.linear = cfg.max_linear * s;
    out.angular = cfg.max_angular * std::clamp(2.0 * e / kPi, -1.0, 1.0);
    return out;
  }
  if (std::abs(e) <= kPi / 2) {
    out.linear = cfg.max_linear * s * std::cos(e);
    out.angular = cfg.max_angular * s * std::clamp(2.0 * e / kPi, -1.0, 1.0);
  } else if (reverse) {
    const double rear = e - (e > 0 ? kPi : -kPi);  // the angle from straight behind, in [-pi/2, pi/2]
    out.linear = cfg.max_linear * s * std::cos(e);
    out.angular = cfg.max_angular * s * std::clamp(2.0 * rear / kPi, -1.0, 1.0);
  } else {
    out.linear = 0.0;
    out.angular = cfg.max_angular * s * (e > 0 ? 1.0 : -1.0);
  }
  return out;
}

Velocity DriveMapper::map(const ActionVector& v, bool reverse) {
  Velocity out = to_velocity(v, cfg_, reverse);
  const double e = v.orientation();
  const bool in_place = cfg_.speed == DriveSpeed::kCosine && !reverse && v.is_finite() && !v.is_zero() &&
                        std::abs(e) > kPi / 2;
  if (!in_place) {
    last_turn_ = 0;
    return out;
  }
  const int wanted = e > 0 ? 1 : -1;
  if (last_turn_ != 0 && wanted != last_turn_ && std::abs(e) > kPi - deg_to_rad(cfg_.turn_hysteresis_deg))
    out.angular = -out.angular;  // keep turning the way we were
  last_turn_ = out.angular > 0 ? 1 : -1;
  return out;
}

}  // namespace usar::controller
