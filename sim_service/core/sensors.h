#pragma once

#include <memory>
#include <vector>

#include "common/core/perception.h"
#include "common/core/rng.h"
#include "sim_service/core/point_grid.h"
#include "sim_service/core/ray_caster.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// The robots' exteroceptive sensors (thesis 4.3, 5.3.1), computed from the
/// world and the robots' true poses:
/// - laser: SICK-like scan of the static boxes and the other robots; victims do
///   not reflect it;
/// - camera blob finder: victims (green real, blue negative, but one ambiguous
///   colour beyond the identification range) and other robots (red); obstacles
///   never produce blobs and block the view when `camera_occluded_by_obstacles`;
/// - fiducial finder: victims' beacon ids within range, field of view and an
///   unobstructed line of sight (always: the beacon is read optically).
class Sensors {
 public:
  Sensors(const World& world, const SimConfig& cfg, bool camera_occluded_by_obstacles);

  /// The robots' true poses for this tick's queries (call after every physics step).
  void set_robots(const std::vector<Pose2D>& poses);

  /// Laser scan of robot `i`; Gaussian range noise (sd laser.noise_sd_m) from `noise`.
  void laser(std::size_t i, LaserScan& out, Rng& noise);
  /// Camera blobs of robot `i`: victims first, then robots, each in index order.
  void camera(std::size_t i, std::vector<Blob>& out);
  /// Fiducials (victim beacons) robot `i` reads, in victim order.
  void fiducials(std::size_t i, std::vector<FiducialReading>& out);

  RayCaster& rays() { return *rays_; }

 private:
  bool visible(const Vec2& from, const Vec2& to, bool occluded);

  const World& world_;
  SimConfig cfg_;
  bool occluded_;
  std::unique_ptr<RayCaster> rays_;
  BeamPattern beams_;
  std::vector<Pose2D> poses_;
  std::vector<Vec2> robot_points_, victim_points_;
  PointGrid robot_grid_, victim_grid_;
  std::vector<std::size_t> scratch_;
};

}  // namespace usar::sim
