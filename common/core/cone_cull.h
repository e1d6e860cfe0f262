#pragma once

#include <cmath>

#include "common/core/geometry.h"

namespace usar {

/// A cheap, conservative pre-test for "is this direction outside the camera's wedge" (|bearing| >
/// `half_fov`), without atan2: true only for directions at least 1e-6 rad outside the wedge, where
/// the exact test (`|pose.bearing_to(p)| > half_fov`) says outside too; false means "ask the exact
/// test". So a loop that skips on it keeps exactly the cells the exact test keeps, bit for bit
/// (the sweeps of SearchedArea::mark_view and sim::CoverageTracker::observe).
/// Off (never true) for a wedge within 1e-6 rad of the full circle, and for a non-finite heading.
class ConeCull {
 public:
  ConeCull(const Pose2D& pose, double half_fov)
      : hx_(std::cos(pose.theta)),
        hy_(std::sin(pose.theta)),
        cos_limit_(half_fov + kMargin < kPi ? std::cos(half_fov + kMargin) : -2.0) {}

  /// `v`: the displacement from the camera to the point; `length`: its norm (> 0).
  bool surely_outside(const Vec2& v, double length) const { return hx_ * v.x() + hy_ * v.y() < cos_limit_ * length; }

 private:
  static constexpr double kMargin = 1e-6;  ///< rad; far above the rounding of either test (about 1e-15)
  double hx_, hy_, cos_limit_;
};

}  // namespace usar
