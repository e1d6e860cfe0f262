#pragma once

#include <stdexcept>
#include <vector>

#include "sim_service/core/box_geometry.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// The generator could not meet its inputs (e.g. a coverage too high for the spacing rules).
class GenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The chapter-5 environment generator (thesis 5.3.2), deterministic for a seed:
/// 1. voids: rectangles with interior sides of void_min_m .. void_max_m (whole
///    obstacles, drawn independently), walled by touching obstacles, with
///    void_min_openings .. void_max_openings openings of 1 ..
///    void_opening_max_obstacles missing wall obstacles (never a corner); placed
///    at random, discarded if they overlap another void, and added while they
///    fit the coverage budget (at most max_voids);
/// 2. single obstacles at random positions at least spacing_obstacle_void_m
///    from every void's footprint and spacing_obstacle_obstacle_m from every
///    other obstacle, until the coverage is the target (within half an obstacle);
/// 3. victims (real, then negative) spacing_victim_obstacle_m from obstacles and
///    spacing_victim_victim_m from each other;
/// 4. robots spacing_robot_obstacle_m from obstacles and the arena walls and
///    spacing_robot_robot_m from each other, with random headings.
/// Throws GenerationError naming the step, what was placed and which rule
/// stopped it when the inputs cannot be met (or the coverage would miss the
/// target by more than coverage_tolerance).
World generate_world(const GeneratorConfig& cfg);

/// A void's footprint: its interior grown by one obstacle (`obstacle_size`) on every side (its walls).
Aabb void_footprint(const Void& v, double obstacle_size);

/// For each obstacle, the index of the void whose wall it belongs to, or -1 for a single obstacle.
std::vector<int> wall_membership(const World& w);

/// Checks the inputs; throws GenerationError naming the first bad one.
void validate(const GeneratorConfig& cfg);

}  // namespace usar::sim
