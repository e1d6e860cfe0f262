#pragma once

#include <cmath>

#include "common/core/geometry.h"

namespace usar::controller {

/// The thesis's action vector (eq. 3.1): a magnitude (urgency, >= 0) and an
/// orientation (rad, robot frame: 0 = straight ahead, + = left). Stored in
/// component form so sums (eq. 3.4) are plain additions; the polar form is
/// derived on demand.
///
/// Choice (thesis eq. 3.5 writes arctan(x/y)): with x ahead and y left the
/// orientation is atan2(y, x), so a vector straight ahead has orientation 0
/// and one to the left +pi/2, consistent with eq. 3.3 (x = M cos, y = M sin).
class ActionVector {
 public:
  ActionVector() = default;
  /// From magnitude and orientation; a negative magnitude points the other way.
  static ActionVector polar(double magnitude, double orientation) {
    return ActionVector(magnitude * std::cos(orientation), magnitude * std::sin(orientation));
  }
  static ActionVector components(double x, double y) { return ActionVector(x, y); }

  double x() const { return x_; }
  double y() const { return y_; }
  Vec2 xy() const { return {x_, y_}; }
  double magnitude() const { return std::hypot(x_, y_); }
  /// In (-pi, pi]; 0 for the zero vector.
  double orientation() const { return (x_ == 0.0 && y_ == 0.0) ? 0.0 : std::atan2(y_, x_); }
  bool is_zero() const { return x_ == 0.0 && y_ == 0.0; }
  bool is_finite() const { return std::isfinite(x_) && std::isfinite(y_); }

  /// Magnitude multiplied by `gain` (eq. 3.2), orientation unchanged.
  ActionVector scaled(double gain) const { return ActionVector(x_ * gain, y_ * gain); }
  ActionVector operator+(const ActionVector& o) const { return ActionVector(x_ + o.x_, y_ + o.y_); }
  ActionVector& operator+=(const ActionVector& o) {
    x_ += o.x_;
    y_ += o.y_;
    return *this;
  }

 private:
  ActionVector(double x, double y) : x_(x), y_(y) {}
  double x_ = 0.0;
  double y_ = 0.0;
};

}  // namespace usar::controller
