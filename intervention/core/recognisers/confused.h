#pragma once

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// Visits of one landmark, as the confused recogniser counts them.
struct LandmarkVisits {
  std::uint32_t landmark = 0;
  std::uint64_t total = 0;      ///< visits since the service started
  std::uint64_t in_window = 0;  ///< visits that began within the window
  SimTime last_seen;
};

/// Counts visits: runs of sightings separated by less than `revisit_gap`
/// belong to one visit; a visit is in the window if it began at or after `since`.
LandmarkVisits count_visits(std::uint32_t id, const LandmarkLog::Landmark& l, SimTime revisit_gap, SimTime since);

/// confused (thesis 3.4.1, 4.7.4): the robot keeps coming back to the same
/// place: a landmark (victim beacon, read by the fiducial finder) sensed more
/// than `total_threshold` times in total, or more than `window_threshold`
/// times within the last `window_s`.
///
/// One "sensing" is one visit: the cycles in which the beacon is in view,
/// with gaps shorter than `revisit_gap_s` bridged. A robot that parks next to
/// a beacon, or drives past it twice, has visited it once or twice, not once
/// per perception cycle.
class ConfusedRecogniser final : public Recogniser {
 public:
  static RecogniserTypeInfo type_info();
  explicit ConfusedRecogniser(const ParamSet& p);

  Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const override;

 private:
  std::uint64_t total_threshold_;
  std::uint64_t window_threshold_;
  SimTime window_;
  SimTime revisit_gap_;
};

}  // namespace usar::intervention
