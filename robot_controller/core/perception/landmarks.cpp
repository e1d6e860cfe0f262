#include "robot_controller/core/perception/landmarks.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

LandmarksSchema::LandmarksSchema(const PerceptionConfig& cfg)
    : revisit_s_(cfg.landmark_revisit_s), capacity_(std::max(1, cfg.max_landmarks)) {
  landmarks_.reserve(static_cast<std::size_t>(capacity_));
}

const Landmark* LandmarksSchema::find(std::uint32_t id) const {
  for (const auto& l : landmarks_)
    if (l.id == id) return &l;
  return nullptr;
}

double LandmarksSchema::age(std::uint32_t id, SimTime now) const {
  const Landmark* l = find(id);
  return l == nullptr ? -1.0 : (now - l->last_seen).seconds();
}

void LandmarksSchema::update(const std::vector<FiducialReading>& fiducials, SimTime now) {
  for (const auto& f : fiducials) {
    if (!std::isfinite(f.range) || !std::isfinite(f.bearing)) continue;
    auto it = std::find_if(landmarks_.begin(), landmarks_.end(), [&](const Landmark& l) { return l.id == f.id; });
    if (it == landmarks_.end()) {
      if (static_cast<int>(landmarks_.size()) >= capacity_) {
        ++dropped_;
        continue;
      }
      Landmark l;
      l.id = f.id;
      l.visits = 1;
      l.sightings = 1;
      l.first_seen = now;
      l.last_seen = now;
      landmarks_.push_back(l);
      continue;
    }
    if (it->last_seen == now) continue;  // read twice in one cycle
    if ((now - it->last_seen).seconds() >= revisit_s_) ++it->visits;
    ++it->sightings;
    it->last_seen = now;
  }
}

}  // namespace usar::controller
