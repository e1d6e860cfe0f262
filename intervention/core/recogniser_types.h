#pragma once

#include <memory>
#include <string>
#include <vector>

#include "intervention/core/intervention_config.h"
#include "intervention/core/recogniser.h"

namespace usar::intervention {

// The registry of recogniser types (the thesis's knowledge base): every type
// the service can run, by name, with its parameters. A profile picks from it
// by name (intervention.recognisers.<name>.type); adding a type is one class
// in recognisers/<type>.h and one line in recogniser_types.cpp.

/// Every registered recogniser type, in a stable order.
const std::vector<RecogniserTypeInfo>& recogniser_types();

/// The type named `type`, or nullptr.
const RecogniserTypeInfo* find_recogniser_type(const std::string& type);

/// The recognisers a profile gets unless it says otherwise: one of each type,
/// named after its type, at its defaults.
std::vector<RecogniserConfig> default_recognisers();

/// Checks a configured recogniser against its type: known type, parameters
/// known and in range, hysteresis >= 1. Returns readable problems (empty = valid).
std::vector<std::string> check_recogniser(const RecogniserConfig& cfg);

/// Builds the recogniser `cfg` configures; throws std::invalid_argument for an
/// unknown type or invalid parameters (check_recogniser's problems).
std::unique_ptr<Recogniser> make_recogniser(const RecogniserConfig& cfg);

}  // namespace usar::intervention
