#pragma once

#include <string>
#include <vector>

#include "robot_controller/core/controller_config.h"

namespace usar::controller {

// Behaviour sets as YAML documents (thesis 4.7.3: "behaviors can also be saved
// to a file or loaded from a file"): BEHAVIOUR_SAVE replies with one,
// BEHAVIOUR_LOAD and BEHAVIOUR_ADD carry one. The layout is the profile's:
//
//   active: explore
//   behaviours:
//     explore:
//       schemas:
//         noise: {type: noise, gain: 10, params: {persistence: 100}}
//         ...
//
// A single behaviour (BEHAVIOUR_ADD) is either `{schemas: {...}}` or
// `{<name>: {schemas: {...}}}`.

/// The YAML of a behaviour set; parse_behaviour_set() reads it back to the same configs.
std::string behaviour_set_to_yaml(const std::string& active, const std::vector<BehaviourConfig>& behaviours);

struct ParsedBehaviours {
  bool ok = false;
  std::string error;  ///< every problem, one per line, when !ok
  std::string active;
  std::vector<BehaviourConfig> behaviours;
};

/// Parses a behaviour set document strictly (unknown keys, types, ranges).
/// `source` names the document in messages (e.g. "BEHAVIOUR_LOAD document"). Never throws.
ParsedBehaviours parse_behaviour_set(const std::string& text, const std::string& source);

/// Parses one behaviour; `name` is used when the document does not name it. Never throws.
ParsedBehaviours parse_behaviour(const std::string& text, const std::string& name, const std::string& source);

}  // namespace usar::controller
