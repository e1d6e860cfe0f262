#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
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
/// an operator's label is authoritative and may correct a robot's. A candidate is matched to the
/// nearest record within `merge_distance` (of equally near ones, the highest id), found through a
/// grid of records by position, so a batch costs O(candidates), not O(candidates x records).
class VictimRegistry {
 public:
  explicit VictimRegistry(double merge_distance_m);
  /// A copy has its own grid (of its own records); a move keeps the records where they are.
  VictimRegistry(const VictimRegistry& other);
  VictimRegistry& operator=(const VictimRegistry& other);
  VictimRegistry(VictimRegistry&&) = default;
  VictimRegistry& operator=(VictimRegistry&&) = default;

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
  /// The record a candidate at `p` merges into: the nearest within merge_, ties to the highest id.
  VictimRecord* nearest(const Vec2& p);
  /// Files every record anew (after records_ was replaced).
  void reindex();
  /// The grid cell of `p`; nothing if it is too far out (or not finite) for one.
  std::optional<std::uint64_t> cell_key(const Vec2& p) const;
  /// Files `r` under `key` (the far records without one); unfile() takes it out.
  void file(VictimRecord* r, std::optional<std::uint64_t> key);
  void unfile(VictimRecord* r, std::optional<std::uint64_t> key);

  double merge_;
  double cell_m_;  ///< the grid's cell side (>= merge_, so a match lies in the 3 x 3 cells around)
  std::uint32_t next_id_ = 1;
  std::uint64_t revision_ = 0;
  std::map<std::uint32_t, VictimRecord> records_;
  /// The records by grid cell (packed cell coordinates; records_ keeps them in place); records
  /// too far out for a cell (or not finite) are in far_, looked at for every candidate.
  std::unordered_map<std::uint64_t, std::vector<VictimRecord*>> grid_;
  std::vector<VictimRecord*> far_;
};

}  // namespace usar::bridge
