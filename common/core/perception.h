#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"

namespace usar {

// What one robot perceives in one cycle, as plain types shared by the
// simulation (which produces it), the controllers and the intervention service
// (which consume it). The DDS nodes convert SensorFrame_ to and from this once.

enum class BlobColour {
  kRed,       ///< another robot
  kGreen,     ///< a real victim, within the identification range
  kBlue,      ///< a negative victim, within the identification range
  kAmbiguous  ///< a victim of either kind beyond the identification range
};

struct Blob {
  BlobColour colour = BlobColour::kAmbiguous;
  double bearing = 0.0;         ///< rad, robot frame, + = left
  double range = 0.0;           ///< m
  double angular_width = 0.0;   ///< rad
  double angular_height = 0.0;  ///< rad
};

struct FiducialReading {
  std::uint32_t id = 0;
  double bearing = 0.0;  ///< rad, robot frame
  double range = 0.0;    ///< m
};

struct LaserScan {
  double angle_min = 0.0;        ///< rad, bearing of beam 0
  double angle_increment = 0.0;  ///< rad
  double range_min = 0.0;        ///< m
  double range_max = 0.0;        ///< m
  std::vector<float> ranges;     ///< m; +inf = no return within range_max

  double bearing(std::size_t i) const { return angle_min + angle_increment * static_cast<double>(i); }
};

struct Perception {
  Tick tick = 0;
  SimTime stamp;
  Pose2D pose;             ///< odometry (perfect localisation unless drift is on)
  double linear = 0.0;     ///< m/s measured
  double angular = 0.0;    ///< rad/s measured
  LaserScan laser;
  std::vector<Blob> blobs;
  std::vector<FiducialReading> fiducials;
};

/// A differential-drive velocity command.
struct Velocity {
  double linear = 0.0;   ///< m/s, + = forward
  double angular = 0.0;  ///< rad/s, + = counter-clockwise
};

}  // namespace usar
