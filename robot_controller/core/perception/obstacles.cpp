#include "robot_controller/core/perception/obstacles.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

ObstaclesSchema::ObstaclesSchema(std::size_t max_beams) {
  cos_.reserve(max_beams);
  sin_.reserve(max_beams);
  returns_.reserve(max_beams);
}

void ObstaclesSchema::update(const LaserScan& scan) {
  const std::size_t n = scan.ranges.size();
  if (cos_.size() != n || scan.angle_min != cached_min_ || scan.angle_increment != cached_inc_) {
    cos_.resize(n);
    sin_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      cos_[i] = std::cos(scan.bearing(i));
      sin_[i] = std::sin(scan.bearing(i));
    }
    cached_min_ = scan.angle_min;
    cached_inc_ = scan.angle_increment;
  }
  constexpr double kThesisBeamSpacing = 0.5 * kPi / 180.0;
  beam_weight_ = scan.angle_increment > 0.0 ? scan.angle_increment / kThesisBeamSpacing : 1.0;
  angle_min_ = scan.angle_min;
  angle_max_ = n > 0 ? scan.bearing(n - 1) : scan.angle_min;
  returns_.resize(n);  // within the reserved capacity: no allocation; trimmed below
  std::size_t k = 0;
  nearest_ = std::numeric_limits<double>::infinity();
  invalid_ = 0;
  const double rmax = scan.range_max > 0.0 ? scan.range_max : std::numeric_limits<double>::infinity();
  const double rmin = std::max(0.0, scan.range_min);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i];
    if (r >= rmin && r <= rmax) {  // a return (NaN fails both)
      returns_[k++] = {r, scan.bearing(i), cos_[i], sin_[i]};
      if (r < nearest_) nearest_ = r;
    } else if (!(r > rmax)) {
      ++invalid_;  // NaN, negative, below range_min
    }              // else: beyond range_max or +inf, no return
  }
  returns_.resize(k);
}

}  // namespace usar::controller
