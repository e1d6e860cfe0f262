#pragma once

#include <string>
#include <vector>

#include "common/core/params.h"

namespace usar::intervention {

enum class Severity { kInfo, kWarning, kCritical };

/// One configured recogniser: a registered type under a user-chosen name, with
/// its parameters and hysteresis. A profile may configure the same type twice
/// under different names (e.g. stuck and stuck_strict).
struct RecogniserConfig {
  std::string name;
  std::string type;
  bool enabled = true;
  Severity severity = Severity::kWarning;
  int raise_after_cycles = 1;   ///< the condition must hold this many consecutive cycles
  int clear_after_cycles = 10;  ///< and be absent this many before the alert resolves itself
  ParamSet params;
};

struct InterventionConfig {
  int memory_cycles = 5;                   ///< perception memory depth (thesis: 5)
  std::vector<RecogniserConfig> recognisers;  ///< filled with default_recognisers() by the profile loader
  std::string journal_path = "run/alerts.journal";
  int resolved_history = 200;              ///< resolved alerts kept for late joiners
  double offline_lease_s = 1.0;            ///< controller liveliness lease
};

}  // namespace usar::intervention
