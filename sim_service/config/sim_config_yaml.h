#pragma once

#include <string>

#include "common/config/yaml_reader.h"
#include "sim_service/core/sim_config.h"

namespace usar::sim {

/// Reads the profile's `world:` section. Relative world-file paths are resolved
/// against `profile_dir` (the folder of the file that set them).
void read_world_config(config::MapReader& m, WorldConfig& w, const std::string& profile_dir);

/// Reads the profile's `sim:` section.
void read_sim_config(config::MapReader& m, SimConfig& s);

/// Reads generator inputs (shared by `world.generator` and the usar_worldgen tool).
void read_generator_config(config::MapReader& m, GeneratorConfig& g);

/// Reads the difficulty measures' parameters (`world.difficulty`).
void read_difficulty_config(config::MapReader& m, DifficultyConfig& d);

}  // namespace usar::sim
