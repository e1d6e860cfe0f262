#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_service/core/difficulty.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// One generated candidate of a coverage level.
struct CandidateWorld {
  std::uint32_t seed = 0;
  bool generated = false;  ///< false: the generator refused (see `error`)
  std::string error;
  World world;
  DifficultyReport difficulty;
};

struct SelectionConfig {
  int choose = 5;  ///< worlds per coverage level (thesis: 5 of 20)
  int band = 2;    ///< local minima may differ from the median by this much (thesis: 2, once 4)
};

enum class Verdict {
  kChosen,
  kOutsideBand,            ///< local-minima count too far from the median
  kRejectedByHeuristics,   ///< in the band, but more difficult by the 5.3.3 heuristics than the chosen
  kFailed                  ///< not generated
};

struct Decision {
  Verdict verdict = Verdict::kFailed;
  int rank = 0;        ///< 1-based heuristic rank among the worlds in the band (0 outside it)
  std::string reason;  ///< why, in words
};

struct Selection {
  double median = 0.0;      ///< median local-minima count of the generated candidates
  int band = 0;             ///< the band used (widened beyond the configured one if too few worlds fell in it)
  int low = 0, high = 0;    ///< accepted local-minima counts, inclusive
  std::vector<Decision> decisions;  ///< one per candidate, same order
  std::vector<std::size_t> chosen;  ///< indices of the chosen candidates, best first
};

/// Chooses a trial set the way the thesis did (5.4): reject worlds whose
/// local-minima count is farther than `band` from the median (widening the band
/// one step at a time while fewer than `choose` worlds remain), then rank the
/// rest by the heuristics of 5.3.3, least difficult first: fewer inaccessible
/// voids, then fewer narrow passages, then less clustering (then seed), and
/// keep the first `choose`.
Selection select_trial_set(const std::vector<CandidateWorld>& candidates, const SelectionConfig& cfg);

}  // namespace usar::sim
