#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"
#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

/// One victim candidate reported by a robot (its victim perceptual schema).
struct Candidate {
  Vec2 position;                               ///< world frame estimate
  VictimLabel classified = VictimLabel::kUnknown;  ///< the robot's own call (within 1 m)
};

struct VictimRecord {
  std::uint32_t id = 0;
  Vec2 position;
  VictimLabel label = VictimLabel::kUnknown;
  std::string label_source;  ///< "operator", "robot" or ""
  std::string labelled_by;
  std::string first_seen_by;
  SimTime first_seen;
  SimTime labelled_at;
  std::uint32_t sightings = 0;
  /// The registry's change number when this record last changed (new or relabelled): registry-wide,
  /// 1, 2, 3, ... without gaps over the mission (journaled, so a restart continues the count).
  std::uint64_t revision = 0;
};

/// The fleet's shared victim registry (thesis 4.8.2: once an operator labels a
/// victim every robot knows, so none is identified twice). Candidates within
/// `merge_distance` of a record are that victim (its position is the running
/// mean of sightings); a robot's own classification labels an unknown victim;
/// an operator's label is authoritative and may correct a robot's.
class VictimRegistry {
 public:
  explicit VictimRegistry(double merge_distance_m) : merge_(merge_distance_m) {}

  /// Merges a robot's current candidates; returns the ids of records that changed.
  std::vector<std::uint32_t> on_candidates(const std::string& robot_id, const std::vector<Candidate>& candidates,
                                           SimTime now);
  /// An operator's label. Returns the reason if it cannot be applied.
  std::optional<std::string> label(std::uint32_t id, VictimLabel label, const std::string& operator_id, SimTime now);

  /// Replaces the records with `records` (after a restart); new ids and revisions continue above theirs.
  void restore(const std::vector<VictimRecord>& records);

  const VictimRecord* find(std::uint32_t id) const;
  const std::map<std::uint32_t, VictimRecord>& records() const { return records_; }
  /// The newest revision given to a record (0 = none yet).
  std::uint64_t revision() const { return revision_; }

 private:
  double merge_;
  std::uint32_t next_id_ = 1;
  std::uint64_t revision_ = 0;
  std::map<std::uint32_t, VictimRecord> records_;
};

}  // namespace usar::bridge
