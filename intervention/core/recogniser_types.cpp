#include "intervention/core/recogniser_types.h"

namespace usar::intervention {

const std::vector<RecogniserTypeInfo>& recogniser_types() {
  static const std::vector<RecogniserTypeInfo> kTypes = {
      {"stuck",
       "Commanded to move but the position has not changed beyond a tolerance since `lookback_cycles` ago (thesis 4.7.4).",
       Severity::kWarning,
       3,
       5,
       {{"tolerance_m", 0.02, 0.0, 1.0, "m", "movement smaller than this counts as none"},
        {"lookback_cycles", 4.0, 1.0, 100.0, "cycles", "compare with the position this many cycles ago", true},
        {"min_speed", 0.02, 0.0, 10.0, "m/s", "commanded speed (linear, or angular x half the body) above this is 'moving'"}}},
      {"confused",
       "A landmark (victim beacon) sensed more than `total_threshold` times, or more than `window_threshold` times within `window_s` (thesis 3.4.1).",
       Severity::kWarning,
       1,
       50,
       {{"total_threshold", 100.0, 1.0, 1e9, "sightings", "sightings of one landmark in total", true},
        {"window_threshold", 20.0, 1.0, 1e9, "sightings", "sightings of one landmark within the window", true},
        {"window_s", 300.0, 1.0, 1e6, "s", "the sliding window"},
        {"revisit_gap_s", 5.0, 0.0, 1e6, "s", "sightings closer together than this count once (one visit)"}}},
      {"victim_spotted",
       "An object of interest has been seen and no operator has labelled it yet.",
       Severity::kInfo,
       1,
       1,
       {{"max_range_m", 8.0, 0.0, 100.0, "m", "only candidates this close to the robot"}}},
      {"controller_offline",
       "The robot's controller lost DDS liveliness, or its status lags the sim clock by more than `max_tick_lag` ticks.",
       Severity::kCritical,
       1,
       1,
       {{"max_tick_lag", 20.0, 1.0, 1e6, "ticks", "status this many ticks behind the clock counts as offline", true}}},
      {"safe_stop",
       "The simulation stopped the robot because its velocity commands lapsed.",
       Severity::kCritical,
       1,
       1,
       {}},
      {"operator_neglect",
       "A robot in teleoperated or weighted mode has an open alert and no operator input for `neglect_s`; escalates that alert.",
       Severity::kWarning,
       1,
       1,
       {{"neglect_s", 30.0, 1.0, 1e6, "s", "seconds without operator input while an alert is open"}}},
  };
  return kTypes;
}

const RecogniserTypeInfo* find_recogniser_type(const std::string& type) {
  for (const auto& t : recogniser_types())
    if (t.type == type) return &t;
  return nullptr;
}

std::vector<RecogniserConfig> default_recognisers() {
  std::vector<RecogniserConfig> out;
  for (const auto& t : recogniser_types()) {
    RecogniserConfig r;
    r.name = t.type;
    r.type = t.type;
    r.severity = t.default_severity;
    r.raise_after_cycles = t.default_raise_after;
    r.clear_after_cycles = t.default_clear_after;
    r.params = ParamSet::defaults(t.params);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace usar::intervention
