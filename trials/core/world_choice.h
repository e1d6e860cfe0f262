#pragma once

#include <cstdint>
#include <vector>

#include "sim_service/core/sim_config.h"
#include "sim_service/core/trial_selection.h"
#include "trials/core/study.h"

namespace usar::trials {

/// The generator settings of a study's world: the profile's generator `base`
/// with the study's victims, generator seed `seed`, obstacle coverage `level` (0..1) and `robots`;
/// with `arena_scales_with_robots`, a fleet f times the first size gets f times the arena's area
/// (each side sqrt(f) times), victims and voids.
sim::GeneratorConfig study_generator(const sim::GeneratorConfig& base, const StudyConfig& s, std::uint32_t seed,
                                     double level, int robots);

/// One coverage level's candidates (seeds first_seed.., the study's first fleet
/// size) and the trial set chosen from them (thesis 5.3.3).
struct LevelWorlds {
  std::vector<sim::CandidateWorld> candidates;  ///< in seed order; a refused one has `generated` false
  sim::Selection selection;
};
LevelWorlds choose_level_worlds(const StudyConfig& s, const sim::GeneratorConfig& base,
                                const sim::DifficultyConfig& difficulty, double level);

/// Chosen candidate `c` (of coverage `level`) with a fleet of `robots`: the
/// candidate itself for the study's first fleet size, else regenerated from its
/// seed; named like the candidate either way.
sim::World fleet_world(const StudyConfig& s, const sim::GeneratorConfig& base, const sim::CandidateWorld& c,
                       double level, int robots);

}  // namespace usar::trials
