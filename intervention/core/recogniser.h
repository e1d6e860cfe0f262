#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/core/params.h"
#include "intervention/core/intervention_config.h"
#include "intervention/core/perception_memory.h"

namespace usar::intervention {

struct Evidence {
  std::string name;
  double value = 0.0;
};

/// A recogniser's finding for one robot in one cycle.
struct Verdict {
  bool active = false;      ///< the condition holds now
  std::string message;      ///< what is wrong and what the operator can do
  std::vector<Evidence> evidence;
};

/// A situation the operator should know about (thesis 3.4.1): a small class
/// with a name, parameters from the profile and a pure evaluate().
class Recogniser {
 public:
  virtual ~Recogniser() = default;
  /// Pure: the verdict for a robot from its perception memory.
  virtual Verdict evaluate(const PerceptionMemory& memory) const = 0;
};

/// Builds a recogniser of a registered type; nullptr for an unknown type.
std::unique_ptr<Recogniser> make_recogniser(const RecogniserConfig& cfg);

}  // namespace usar::intervention
