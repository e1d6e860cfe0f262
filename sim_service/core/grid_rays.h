#pragma once

#include <cstdint>
#include <vector>

#include "sim_service/core/point_grid.h"
#include "sim_service/core/ray_caster.h"

namespace usar::sim {

/// The fast ray structure (Stage's idea of a grid beside the physics): the
/// static boxes are binned once into a uniform grid of `cell` metres; a scan
/// visits the grid cells around the sensor nearest first and projects each box
/// it finds onto the beams it can cover (its angular span), where an exact slab
/// test in the box's frame gives the entry distance; a per-beam depth buffer
/// keeps the nearest hit and skips boxes that cannot be nearer, and the scan
/// stops once every beam's hit is nearer than the next unvisited cell. Robots
/// are oriented boxes indexed per tick in a PointGrid. Line-of-sight queries
/// walk the grid cells along the segment (Amanatides-Woo) with the same tests.
class GridRays final : public RayCaster {
 public:
  GridRays(const std::vector<Box>& statics, double robot_size, double cell = 1.0);

  void set_robots(const std::vector<Pose2D>& poses) override;
  void scan(const Pose2D& sensor, const BeamPattern& beams, int self, float* out) override;
  bool line_of_sight(const Vec2& a, const Vec2& b) override;
  const char* name() const override { return "grid"; }

 private:
  struct SBox {
    double x, y;    // centre
    double hx, hy;  // half extents
    double c, s;    // cos, sin of the box's angle
    double r;       // circumradius
    bool aligned;   // theta == 0: no rotation needed
  };
  struct Offset {
    int dx, dy;
    double lower_bound;  // m: no point of this cell is nearer to the sensor's cell
  };

  void prepare_pattern(const BeamPattern& beams);
  void project(const SBox& b, const Vec2& o, const BeamPattern& beams);
  bool segment_hits(const SBox& b, const Vec2& a, const Vec2& d) const;
  double max_depth(int n) const;

  std::vector<SBox> boxes_;
  double cell_, gx0_, gy0_;
  int nx_, ny_;
  std::vector<std::uint32_t> cell_start_, cell_items_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_stamp_ = 0;
  std::vector<Offset> spiral_;
  double spiral_range_ = -1.0;

  double robot_half_;
  std::vector<SBox> robots_;
  std::vector<Vec2> robot_points_;
  PointGrid robot_grid_;

  // Per-pattern tables and per-scan scratch (reused: no allocation in steady state).
  BeamPattern pattern_{};
  std::vector<double> rel_c_, rel_s_;
  std::vector<double> dir_x_, dir_y_, inv_x_, inv_y_, depth_;
  bool half_plane_ = false;          // field of view <= 180 deg: cull what is behind it
  double view_angle_ = 0.0, half_fov_ = 0.0;  // rad: the field of view's centre and half width
  double view_x_ = 1.0, view_y_ = 0.0;        // direction of its centre
};

}  // namespace usar::sim
