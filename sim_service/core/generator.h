#pragma once

#include <stdexcept>

#include "sim_service/core/sim_config.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// The generator could not meet its inputs (e.g. a coverage too high for the spacing rules).
class GenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Generates a world from the chapter-5 inputs, deterministically for a seed.
/// Throws GenerationError with the reason when the inputs cannot be met.
World generate_world(const GeneratorConfig& cfg);

}  // namespace usar::sim
