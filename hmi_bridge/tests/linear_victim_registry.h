#pragma once

// The victim registry's merge as it was before its records were indexed by a grid: every
// candidate compared with every record in id order (O(candidates x records) per batch). Kept here
// only as the reference that hmi_bridge/core/victim_registry.h must equal decision for decision
// (victim_registry_index_test.cpp) and as the bench's baseline. Not for use outside tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hmi_bridge/core/victim_registry.h"

namespace usar::bridge::test {

class LinearVictimRegistry {
 public:
  explicit LinearVictimRegistry(double merge_distance_m) : merge_(merge_distance_m) {}

  std::vector<std::uint32_t> on_candidates(const std::string& robot, const std::vector<Candidate>& cs, SimTime now) {
    std::vector<std::uint32_t> changed;
    for (const Candidate& c : cs) {
      if (!std::isfinite(c.position.x()) || !std::isfinite(c.position.y())) continue;
      VictimRecord* best = nullptr;
      double best_d = merge_;
      for (auto& [id, r] : records_) {
        const double d = (r.position - c.position).norm();
        if (d <= best_d) {
          best_d = d;
          best = &r;
        }
      }
      bool dirty = false;
      if (best == nullptr) {
        VictimRecord r;
        r.id = next_id_++;
        r.position = c.position;
        r.first_seen_by = robot;
        r.first_seen = now;
        r.sightings = 1;
        best = &(records_[r.id] = r);
        dirty = true;
      } else {
        ++best->sightings;
        const double w = 1.0 / std::min<double>(best->sightings, 50.0);
        best->position = (1 - w) * best->position + w * c.position;
      }
      if (c.classified != VictimLabel::kUnknown && best->label == VictimLabel::kUnknown) {
        best->label = c.classified;
        best->label_source = "robot";
        best->labelled_by = robot;
        best->labelled_at = now;
        dirty = true;
      }
      if (dirty && std::find(changed.begin(), changed.end(), best->id) == changed.end()) changed.push_back(best->id);
    }
    for (std::uint32_t id : changed) records_[id].revision = ++revision_;
    return changed;
  }

  std::optional<std::string> label(std::uint32_t id, VictimLabel label, const std::string& op, SimTime now) {
    auto it = records_.find(id);
    if (it == records_.end()) return "no victim " + std::to_string(id) + " in the registry";
    if (label == VictimLabel::kUnknown) return "a label must be real or negative";
    VictimRecord& r = it->second;
    r.label = label;
    r.label_source = "operator";
    r.labelled_by = op;
    r.labelled_at = now;
    r.revision = ++revision_;
    return std::nullopt;
  }

  void restore(const std::vector<VictimRecord>& records) {
    records_.clear();
    next_id_ = 1;
    revision_ = 0;
    for (const VictimRecord& r : records) {
      records_[r.id] = r;
      next_id_ = std::max(next_id_, r.id + 1);
      revision_ = std::max(revision_, r.revision);
    }
  }

  const std::map<std::uint32_t, VictimRecord>& records() const { return records_; }
  std::uint64_t revision() const { return revision_; }

 private:
  double merge_;
  std::uint32_t next_id_ = 1;
  std::uint64_t revision_ = 0;
  std::map<std::uint32_t, VictimRecord> records_;
};

}  // namespace usar::bridge::test
