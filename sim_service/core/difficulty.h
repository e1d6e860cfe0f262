#pragma once

#include <vector>

#include "common/core/geometry.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// How hard a world is (thesis 5.3.3): the local-minima count and the three heuristics.
struct DifficultyReport {
  /// Basins of the autonomous potential field in which a point robot (with the
  /// robot's clearance) following the field towards the nearest victim gets
  /// trapped: clusters of local minima of the potential, away from every
  /// victim, in the free space the robots can reach (none in a world without victims).
  int local_minima = 0;
  std::vector<Vec2> minima;        ///< one point per basin (its lowest cell)
  double trapped_fraction = 0.0;   ///< reachable free area whose descent ends in a trap
  /// Heuristic 1: voids no robot can enter (their interior is not reachable from any start).
  int inaccessible_voids = 0;
  /// Heuristic 2: narrow passages between different structures (void walls,
  /// single obstacles, arena walls): groups of gaps of narrow_min_m .. narrow_max_m.
  int narrow_passages = 0;
  int narrow_gaps = 0;             ///< the gaps those passages consist of
  /// Heuristic 3: clustering: coefficient of variation of the obstacle coverage
  /// over cluster_cell_m quadrats (0 = evenly spread; larger = more clustered).
  double clustering = 0.0;
  double free_fraction = 0.0;      ///< free cells / all cells
  double reachable_fraction = 0.0; ///< reachable free cells / free cells
};

/// Evaluates a world. Deterministic; about O(cells x nearby obstacles).
DifficultyReport evaluate_difficulty(const World& world, const DifficultyConfig& cfg = {});

}  // namespace usar::sim
