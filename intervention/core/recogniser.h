#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/core/params.h"
#include "intervention/core/intervention_config.h"
#include "intervention/core/perception_memory.h"

namespace usar::intervention {

/// One number behind an alert, with its unit ("moved_m" = 0.004).
struct Evidence {
  std::string name;
  double value = 0.0;
};

/// A recogniser's finding for one robot in one cycle.
struct Verdict {
  bool active = false;   ///< the condition holds now
  /// The inputs allow no judgement this cycle (too little memory yet, a hole
  /// in the commands, invalid numbers): the condition neither holds nor is
  /// absent, and the hysteresis counts nothing. After a restart this keeps a
  /// restored alert open until there is evidence either way.
  bool undetermined = false;
  std::string message;   ///< what is wrong and what the operator can do
  std::vector<Evidence> evidence;
  /// Escalating recognisers (operator_neglect) name the open alerts whose
  /// severity should rise, instead of raising an alert of their own.
  std::vector<std::uint64_t> escalate;
};

/// What a recogniser does with an active verdict.
enum class RecogniserEffect {
  kRaise,    ///< raise (and later resolve) an alert of its own
  kEscalate  ///< raise the severity of the robot's open alerts named in the verdict
};

/// A recogniser type as the registry and the profile see it: its name, what it
/// does, its defaults and its parameters (names, ranges, units).
struct RecogniserTypeInfo {
  std::string type;
  std::string description;
  Severity default_severity = Severity::kWarning;
  int default_raise_after = 1;
  int default_clear_after = 10;
  double default_hold_off_s = 0.0;
  std::vector<ParamSpec> params;
  RecogniserEffect effect = RecogniserEffect::kRaise;
};

/// A situation the operator should know about (thesis 3.4.1, 4.7.4: an
/// "intervention event" object): a small class with a type, parameters from
/// the profile and a pure evaluate().
class Recogniser {
 public:
  virtual ~Recogniser() = default;
  /// Pure: the verdict for one robot from its perception memory and what the
  /// service knows about the fleet. Never throws; the same inputs give the same verdict.
  virtual Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const = 0;
  /// Perception cycles this recogniser looks back over (the memory keeps at least this many).
  virtual std::size_t cycles_needed() const { return 1; }
  /// Whether `now` (an active verdict) is news compared with the alert that
  /// last resolved itself, whose evidence was `before`: a changed condition is
  /// raised even within the hold-off (RecogniserConfig::hold_off_s). Pure.
  /// By default nothing is news: the same robot and recogniser is the same condition.
  virtual bool changed(const std::vector<Evidence>& before, const Verdict& now) const {
    (void)before;
    (void)now;
    return false;
  }
};

}  // namespace usar::intervention
