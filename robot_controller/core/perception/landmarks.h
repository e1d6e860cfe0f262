#pragma once

#include <cstdint>
#include <vector>

#include "common/core/perception.h"
#include "common/core/sim_time.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// A uniquely identifiable object (a victim's fiducial beacon).
struct Landmark {
  std::uint32_t id = 0;
  std::uint32_t visits = 0;        ///< times the robot came within reading range (thesis 3.4.1: "sensed")
  std::uint64_t sightings = 0;     ///< cycles in which it was read
  SimTime first_seen;
  SimTime last_seen;
};

/// The landmarks perceptual schema (thesis 3.4.1, 4.7.4): how many times the
/// robot has sensed each landmark and when it last did. A *visit* begins when a
/// fiducial is read after `landmark_revisit_s` without reading it, so a robot
/// parked in front of a beacon makes one visit, not ten per second. Memory is
/// fixed at construction (`max_landmarks`); overflow is counted.
class LandmarksSchema {
 public:
  explicit LandmarksSchema(const PerceptionConfig& cfg);

  /// Called in the control loop once per cycle.
  void update(const std::vector<FiducialReading>& fiducials, SimTime now);

  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const Landmark* find(std::uint32_t id) const;
  /// Seconds since landmark `id` was last read; negative if never.
  double age(std::uint32_t id, SimTime now) const;
  std::uint64_t dropped() const { return dropped_; }

 private:
  double revisit_s_;
  int capacity_;
  std::vector<Landmark> landmarks_;
  std::uint64_t dropped_ = 0;
};

}  // namespace usar::controller
