#pragma once

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// victim spotted (thesis 3.4.1, 4.7.4 "victim identifier"): the robot's
/// victim perceptual schema reports an object of interest within
/// `max_range_m` that no one has labelled yet. An object counts as labelled
/// when the fleet's victim registry holds a labelled victim (real or
/// negative) within `match_distance_m` of it. The robot's own classification
/// does not count: the thesis leaves that judgement to the operator.
/// Candidate lists older than `stale_s` are ignored (a silent controller is
/// the offline recogniser's business).
class VictimSpottedRecogniser final : public Recogniser {
 public:
  static RecogniserTypeInfo type_info();
  explicit VictimSpottedRecogniser(const ParamSet& p);

  Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const override;
  /// News within the hold-off: the nearest unlabelled object is another one
  /// (more than `match_distance_m` from the last alert's), or it came within
  /// `classify_range_m` (3 m: close enough to classify) and the last alert's was farther.
  bool changed(const std::vector<Evidence>& before, const Verdict& now) const override;

 private:
  double max_range_;
  double match_distance_;
  SimTime stale_;
  double classify_range_;
};

}  // namespace usar::intervention
