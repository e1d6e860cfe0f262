#include "robot_controller/core/drive.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

Velocity to_velocity(const ActionVector& v, const DriveConfig& cfg) {
  if (!v.is_finite() || v.is_zero()) return {};
  const double s = std::min(1.0, v.magnitude() / cfg.full_speed_magnitude);
  const double e = v.orientation();
  Velocity out;
  if (std::abs(e) <= kPi / 2) {
    out.linear = cfg.max_linear * s * std::cos(e);
    out.angular = cfg.max_angular * s * std::clamp(2.0 * e / kPi, -1.0, 1.0);
  } else {
    out.linear = 0.0;
    out.angular = cfg.max_angular * s * (e > 0 ? 1.0 : -1.0);
  }
  return out;
}

}  // namespace usar::controller
