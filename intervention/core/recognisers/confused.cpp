#include "intervention/core/recognisers/confused.h"

#include <cmath>

namespace usar::intervention {

RecogniserTypeInfo ConfusedRecogniser::type_info() {
  RecogniserTypeInfo t;
  t.type = "confused";
  t.description =
      "A landmark (victim beacon) visited more than `total_threshold` times, or more than `window_threshold` times "
      "within `window_s` (thesis 3.4.1); sightings less than `revisit_gap_s` apart are one visit.";
  t.default_severity = Severity::kWarning;
  t.default_raise_after = 1;
  t.default_clear_after = 50;
  t.params = {
      {"total_threshold", 100.0, 1.0, 1e9, "visits", "visits of one landmark in total", true},
      {"window_threshold", 20.0, 1.0, 1e9, "visits", "visits of one landmark within the window", true},
      {"window_s", 300.0, 1.0, 1e6, "s", "the sliding window"},
      {"revisit_gap_s", 5.0, 0.0, 1e6, "s", "a landmark out of view for less than this is still the same visit"},
  };
  return t;
}

ConfusedRecogniser::ConfusedRecogniser(const ParamSet& p)
    : total_threshold_(static_cast<std::uint64_t>(p.get_or("total_threshold", 100))),
      window_threshold_(static_cast<std::uint64_t>(p.get_or("window_threshold", 20))),
      window_(SimTime::from_seconds(p.get_or("window_s", 300))),
      revisit_gap_(SimTime::from_seconds(p.get_or("revisit_gap_s", 5))) {}

LandmarkVisits count_visits(std::uint32_t id, const LandmarkLog::Landmark& l, SimTime revisit_gap, SimTime since) {
  LandmarkVisits out;
  out.landmark = id;
  out.total = l.dropped_runs;  // forgotten runs count as one visit each
  bool open = false;
  SimTime visit_last;
  for (const SightingRun& r : l.runs) {
    if (open && r.first - visit_last < revisit_gap) {
      visit_last = r.last;  // the same visit continues
      continue;
    }
    open = true;
    visit_last = r.last;
    ++out.total;
    if (r.first >= since) ++out.in_window;
  }
  if (!l.runs.empty()) out.last_seen = l.runs.back().last;
  return out;
}

Verdict ConfusedRecogniser::evaluate(const PerceptionMemory& m, const SharedKnowledge&) const {
  Verdict v;
  if (m.empty()) {
    v.undetermined = true;
    return v;
  }
  const SimTime now = m.newest().stamp;
  const SimTime since = now - window_;
  bool found = false;
  LandmarkVisits worst;
  double worst_ratio = 0.0;
  for (const auto& [id, landmark] : m.landmarks().landmarks()) {
    const LandmarkVisits c = count_visits(id, landmark, revisit_gap_, since);
    const bool over = c.total > total_threshold_ || c.in_window > window_threshold_;
    if (!over) continue;
    const double ratio = std::max(static_cast<double>(c.total) / static_cast<double>(total_threshold_),
                                  static_cast<double>(c.in_window) / static_cast<double>(window_threshold_));
    if (!found || ratio > worst_ratio) {
      worst = c;
      worst_ratio = ratio;
      found = true;
    }
  }
  if (!found) return v;
  const double minutes = window_.seconds() / 60.0;
  v.active = true;
  v.message = m.robot_id() + " seems confused: it keeps returning to landmark " + std::to_string(worst.landmark) +
              " (" + std::to_string(worst.in_window) + " visits in the last " +
              format_number(std::round(minutes * 10) / 10) + " min, limit " + std::to_string(window_threshold_) +
              "; " + std::to_string(worst.total) + " in total, limit " + std::to_string(total_threshold_) +
              "); send it somewhere new with waypoints or switch its behaviour";
  v.evidence = {{"landmark", static_cast<double>(worst.landmark)},
                {"visits_in_window", static_cast<double>(worst.in_window)},
                {"visits_total", static_cast<double>(worst.total)},
                {"window_s", window_.seconds()}};
  return v;
}

}  // namespace usar::intervention
