#include "robot_controller/core/perception/victims.h"

#include <algorithm>
#include <cmath>

namespace usar::controller {

VictimsSchema::VictimsSchema(const PerceptionConfig& cfg) : cfg_(cfg) {
  tracked_.reserve(static_cast<std::size_t>(std::max(1, cfg_.max_victims)));
  registry_.reserve(static_cast<std::size_t>(std::max(1, cfg_.max_victims)));
}

TrackedVictim* VictimsSchema::find_mutable(std::uint32_t id) {
  for (auto& v : tracked_)
    if (v.id == id) return &v;
  return nullptr;
}

const TrackedVictim* VictimsSchema::find(std::uint32_t id) const {
  for (const auto& v : tracked_)
    if (v.id == id) return &v;
  return nullptr;
}

void VictimsSchema::link_registry(TrackedVictim& v) {
  const RegistryEntry* best = nullptr;
  double best_d = cfg_.registry_match_m;
  for (const auto& e : registry_) {
    const double d = (e.position - v.position).norm();
    if (d <= best_d) {
      best_d = d;
      best = &e;
    }
  }
  if (best == nullptr) return;
  v.registry_id = best->victim_id;
  if (best->label != VictimClass::kUnknown) v.label = best->label;
}

void VictimsSchema::update(const Pose2D& pose, const std::vector<Blob>& blobs, SimTime now) {
  for (auto& v : tracked_) v.seen_now = false;
  seen_now_ = 0;
  for (const Blob& b : blobs) {
    if (b.colour == BlobColour::kRed) continue;  // another robot
    if (!std::isfinite(b.range) || !std::isfinite(b.bearing) || b.range < 0.0) continue;
    const double a = pose.theta + b.bearing;
    const Vec2 p(pose.x + b.range * std::cos(a), pose.y + b.range * std::sin(a));
    TrackedVictim* match = nullptr;
    double best = cfg_.duplicate_threshold_m;
    for (auto& v : tracked_) {
      const double d = (v.position - p).norm();
      if (d <= best) {
        best = d;
        match = &v;
      }
    }
    if (match == nullptr) {
      if (static_cast<int>(tracked_.size()) >= cfg_.max_victims) {
        ++dropped_;
        continue;
      }
      tracked_.emplace_back();
      match = &tracked_.back();
      match->id = next_id_++;
      match->position = p;
      match->first_seen = now;
      link_registry(*match);
    } else {
      // Running mean over the first sightings, then a slowly moving average.
      const double w = 1.0 / static_cast<double>(std::min<std::uint32_t>(match->sightings + 1, 20));
      match->position += w * (p - match->position);
    }
    if (!match->seen_now) {
      ++match->sightings;
      ++seen_now_;
    }
    match->seen_now = true;
    match->last_seen = now;
    match->range = b.range;
    match->bearing = b.bearing;
    const bool close_enough = b.range <= cfg_.classify_range_m && b.range <= cfg_.identify_range_m;
    if (close_enough && match->classified == VictimClass::kUnknown) {
      if (b.colour == BlobColour::kGreen) match->classified = VictimClass::kReal;
      if (b.colour == BlobColour::kBlue) match->classified = VictimClass::kNegative;
      if (match->classified != VictimClass::kUnknown) match->classified_range = b.range;
    }
  }
}

void VictimsSchema::apply_registry(const RegistryEntry& e) {
  if (!std::isfinite(e.position.x()) || !std::isfinite(e.position.y())) return;
  auto it = std::find_if(registry_.begin(), registry_.end(), [&](const auto& r) { return r.victim_id == e.victim_id; });
  if (it != registry_.end()) {
    *it = e;
  } else if (static_cast<int>(registry_.size()) < cfg_.max_victims) {
    registry_.push_back(e);
  } else {
    ++dropped_;
    return;
  }
  // Re-link every tracked victim near the entry (a label applies to what it names).
  for (auto& v : tracked_) {
    if ((v.position - e.position).norm() > cfg_.registry_match_m) continue;
    v.registry_id = e.victim_id;
    if (e.label != VictimClass::kUnknown) v.label = e.label;
  }
}

void VictimsSchema::give_up(std::uint32_t id) {
  if (TrackedVictim* v = find_mutable(id)) v->given_up = true;
}

const TrackedVictim* VictimsSchema::nearest_of_interest(const Pose2D& pose, SimTime now, double seen_within_s) const {
  const TrackedVictim* best = nullptr;
  double best_d = 0.0;
  for (const auto& v : tracked_) {
    if (!v.of_interest()) continue;
    if ((now - v.last_seen).seconds() > seen_within_s) continue;
    const double d = pose.distance_to(v.position);
    if (best == nullptr || d < best_d) {
      best = &v;
      best_d = d;
    }
  }
  return best;
}

}  // namespace usar::controller
