#pragma once

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// operator neglect (beyond the thesis): a robot whose mediator depends on
/// the operator (teleoperated or weighted mode) has an open alert and has
/// had no operator input for `neglect_s`, counted from the later of the last
/// input and the alert being raised. It raises no alert of its own: it
/// escalates each such alert's severity by one level, once, up to this
/// recogniser's configured `severity`.
class OperatorNeglectRecogniser final : public Recogniser {
 public:
  static RecogniserTypeInfo type_info();
  explicit OperatorNeglectRecogniser(const ParamSet& p);

  Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const override;

 private:
  double neglect_s_;
};

}  // namespace usar::intervention
