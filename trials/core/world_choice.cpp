#include "trials/core/world_choice.h"

#include <cmath>

#include "sim_service/core/difficulty.h"
#include "sim_service/core/generator.h"

namespace usar::trials {

sim::GeneratorConfig study_generator(const sim::GeneratorConfig& base, const StudyConfig& s, std::uint32_t seed,
                                     double level, int robots) {
  sim::GeneratorConfig g = base;
  g.seed = seed;
  g.obstacle_coverage = level;
  g.robots = robots;
  g.real_victims = s.real_victims;
  g.negative_victims = s.negative_victims;
  if (s.arena_scales_with_robots && !s.robots.empty() && robots != s.robots.front()) {
    const double f = static_cast<double>(robots) / static_cast<double>(s.robots.front());
    g.width_m = base.width_m * std::sqrt(f);
    g.height_m = base.height_m * std::sqrt(f);
    auto scaled = [f](int n) { return static_cast<int>(std::lround(n * f)); };
    g.real_victims = scaled(s.real_victims);
    g.negative_victims = scaled(s.negative_victims);
    g.max_voids = scaled(base.max_voids);
  }
  return g;
}

LevelWorlds choose_level_worlds(const StudyConfig& s, const sim::GeneratorConfig& base,
                                const sim::DifficultyConfig& difficulty, double level) {
  LevelWorlds out;
  for (int k = 0; k < s.candidates_per_level; ++k) {
    sim::CandidateWorld c;
    const sim::GeneratorConfig g =
        study_generator(base, s, static_cast<std::uint32_t>(s.first_seed + k), level, s.robots.front());
    c.seed = g.seed;
    try {
      c.world = sim::generate_world(g);
      c.difficulty = sim::evaluate_difficulty(c.world, difficulty);
      c.generated = true;
    } catch (const sim::GenerationError& e) {
      c.error = e.what();
    }
    out.candidates.push_back(std::move(c));
  }
  sim::SelectionConfig sel;
  sel.choose = s.worlds_per_level;
  sel.band = s.selection_band;
  out.selection = sim::select_trial_set(out.candidates, sel);
  return out;
}

sim::World fleet_world(const StudyConfig& s, const sim::GeneratorConfig& base, const sim::CandidateWorld& c,
                       double level, int robots) {
  sim::World w = robots == s.robots.front() ? c.world : sim::generate_world(study_generator(base, s, c.seed, level, robots));
  w.name = c.world.name;
  return w;
}

}  // namespace usar::trials
