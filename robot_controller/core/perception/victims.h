#pragma once

#include <cstdint>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/perception.h"
#include "common/core/sim_time.h"
#include "common/core/victims.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// What is known about a victim-like object: the fleet's victim label.
using VictimClass = VictimLabel;

/// One victim the robot has seen, in the world frame.
struct TrackedVictim {
  std::uint32_t id = 0;             ///< this robot's own number for it (1, 2, ...)
  Vec2 position{0.0, 0.0};          ///< world frame, averaged over sightings
  SimTime first_seen;
  SimTime last_seen;
  std::uint32_t sightings = 0;      ///< cycles in which it was seen
  VictimClass classified = VictimClass::kUnknown;  ///< the robot's own call (only within classify range)
  double classified_range = 0.0;    ///< m, distance at which the robot classified it
  VictimClass label = VictimClass::kUnknown;       ///< the fleet registry's label (the operator's call)
  std::uint32_t registry_id = 0;    ///< 0 = not matched to a registry entry
  bool given_up = false;            ///< an approach to it failed; never approached again
  bool seen_now = false;            ///< seen in the current cycle
  double range = 0.0;               ///< m, last sighting
  double bearing = 0.0;             ///< rad, robot frame, last sighting

  /// Identified: classified by this robot or labelled in the registry. An
  /// identified victim is never approached or identified again.
  bool identified() const { return classified != VictimClass::kUnknown || label != VictimClass::kUnknown; }
  /// An object of interest: not identified, not given up.
  bool of_interest() const { return !identified() && !given_up; }
};

/// An entry of the fleet's victim registry (rt/usar/victim_registry).
using RegistryEntry = RegistryRecord;

/// The victims perceptual schema (thesis 4.5.1).
///
/// - Green and blue blobs are victims; red blobs are other robots and ignored.
/// - The robot classifies a blob only within `classify_range_m` (1 m): green is
///   a real victim, blue a negative one. Farther away every victim blob is an
///   unknown *object of interest* the robot must approach to identify, even
///   though the camera shows true colours up to 3 m (that range is the
///   operator's, thesis 3.4.1), and colours beyond `identify_range_m` are never trusted.
/// - Positions are estimated in the world frame from the robot's pose and the
///   blob's range and bearing; a sighting within `duplicate_threshold_m` of a
///   tracked victim is that victim (thesis: "the victim is not considered distinct").
/// - Registry labels mark victims identified, including ones this robot has not
///   seen yet (remembered and applied when it does).
///
/// Memory is fixed at construction (`max_victims`); sightings beyond it are
/// counted in dropped().
class VictimsSchema {
 public:
  explicit VictimsSchema(const PerceptionConfig& cfg);

  /// Called in the control loop once per cycle. Non-finite blobs are skipped.
  void update(const Pose2D& pose, const std::vector<Blob>& blobs, SimTime now);
  /// Applies a registry entry (create or update). Entries without a label only
  /// link the registry id.
  void apply_registry(const RegistryEntry& e);
  /// Marks a victim so it is never approached again (a failed approach).
  void give_up(std::uint32_t id);

  const std::vector<TrackedVictim>& tracked() const { return tracked_; }
  const TrackedVictim* find(std::uint32_t id) const;
  /// The nearest object of interest seen within the last `seen_within_s`, or nullptr.
  const TrackedVictim* nearest_of_interest(const Pose2D& pose, SimTime now, double seen_within_s) const;
  /// Victims seen in the current cycle.
  int seen_now() const { return seen_now_; }
  /// Sightings not tracked because the memory was full.
  std::uint64_t dropped() const { return dropped_; }
  const PerceptionConfig& config() const { return cfg_; }

 private:
  TrackedVictim* find_mutable(std::uint32_t id);
  void link_registry(TrackedVictim& v);

  PerceptionConfig cfg_;
  std::vector<TrackedVictim> tracked_;
  std::vector<RegistryEntry> registry_;
  std::uint32_t next_id_ = 1;
  int seen_now_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace usar::controller
