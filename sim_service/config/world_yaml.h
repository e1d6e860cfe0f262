#pragma once

#include <string>

#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// Loads a world file (YAML: name, seed, size, obstacles, voids, victims,
/// robots). Strict: unknown keys and bad values throw config::ConfigError
/// naming the file, the line and what is allowed.
World load_world(const std::string& file);

/// Parses world YAML text; `origin` names it in errors.
World parse_world(const std::string& text, const std::string& origin);

/// The world a profile's `world` section names: its file loaded, or generated. Throws if the
/// world has no robots (or as load_world).
World make_world(const WorldConfig& c);

/// The world as YAML text; load_world(save) gives the same world back.
std::string world_to_yaml(const World& w);

/// Writes world_to_yaml(w) to `file`; throws std::runtime_error if it cannot.
void save_world(const World& w, const std::string& file);

}  // namespace usar::sim
