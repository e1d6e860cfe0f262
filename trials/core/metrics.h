#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"
#include "common/core/victims.h"
#include "hmi_bridge/core/commands.h"
#include "sim_service/core/coverage.h"
#include "sim_service/core/world.h"

namespace usar::trials {

/// The thesis's four measures (5.5), from ground truth (docs/trials.md):
/// - coverage: the fraction of free area that has been inside some robot's
///   camera view within the identification range, with line of sight
///   (sim::CoverageTracker);
/// - victims correctly identified: true victims whose registry entry carries
///   the right label (real as real, negative as negative), by robot or operator;
/// - time immobile: seconds, summed over robots, that a robot was commanded to
///   move forward but did not move;
/// - operator interactions, by kind (the bridge's counts).
struct TrialSample {
  double time_s = 0.0;
  double coverage = 0.0;
  int victims_correct = 0;
  int real_correct = 0;
  int negative_correct = 0;
  int misclassified = 0;
  double time_immobile_s = 0.0;
  std::uint64_t interactions = 0;
  std::map<std::string, std::uint64_t> interactions_by_kind;
  /// The thesis's subset: waypoints created, waypoint gain changes, waypoint resets.
  std::uint64_t thesis_interactions() const;
};

struct RegistryEntry {
  Vec2 position;
  VictimLabel label = VictimLabel::kUnknown;
};

/// One robot's ground truth for one tick (the runner assembles them into whole ticks:
/// lockstep::WholeTicks).
struct TruthObservation {
  std::string robot_id;
  Pose2D pose;
  double commanded_linear = 0.0;
};

/// Every version of the bridge's registry records, each with the tick the bridge decided it at,
/// so that a sample taken at tick k counts what the registry said at k, in every run: records
/// arrive on their own time, and one decided by k may come after the sample was taken, or a
/// newer version before it.
class RegistryHistory {
 public:
  void add(std::uint32_t victim_id, Tick decided, const RegistryEntry& e);
  /// Per victim, the newest version decided at or before `k` (of equal ticks, the later written).
  std::vector<RegistryEntry> as_of(Tick k) const;

 private:
  std::map<std::uint32_t, std::vector<std::pair<Tick, RegistryEntry>>> versions_;  ///< in arrival order
};

/// Every version of an operator's interaction counts, each with the tick the bridge counted
/// it at (in lockstep it publishes them at once, stamped with its decision tick), so a sample
/// taken at tick k has the counts as of k in every run, whenever they arrived.
class InteractionHistory {
 public:
  void add(Tick counted, std::uint64_t total, std::map<std::string, std::uint64_t> by_kind);
  /// The newest version counted at or before `k` (of equal ticks, the later written), into `s`;
  /// none yet = zero.
  void apply_as_of(Tick k, TrialSample& s) const;
  bool empty() const { return versions_.empty(); }

 private:
  struct Version {
    Tick tick;
    std::uint64_t total;
    std::map<std::string, std::uint64_t> by_kind;
  };
  std::vector<Version> versions_;  ///< in arrival order
};

class MetricsRecorder {
 public:
  struct Params {
    sim::CoverageTracker::Params coverage;
    double immobile_commanded_mps = 0.02;  ///< commanded forward speed that counts as "commanded to move"
    double immobile_moved_m = 0.005;       ///< moved less than this in a tick = did not move
    double victim_match_m = 0.6;           ///< a registry entry this close to a true victim is that victim
  };
  MetricsRecorder(const sim::World& world, Params p);

  /// One robot's truth for one tick: its pose and the forward speed it was commanded.
  void on_robot_tick(const std::string& robot_id, const Pose2D& pose, double commanded_linear, double tick_s);
  void set_interactions(std::uint64_t total, std::map<std::string, std::uint64_t> by_kind);

  /// Coverage, time immobile and interactions now; the victim counts are score_victims()'s.
  TrialSample sample(double time_s) const;
  /// The victim counts of `s` (victims_correct, real_correct, negative_correct, misclassified)
  /// from `registry` (the runner's RegistryHistory::as_of the row's tick, once every record is in).
  void score_victims(const std::vector<RegistryEntry>& registry, TrialSample& s) const;
  double coverage() const { return coverage_.coverage(); }
  /// The free area coverage is a fraction of (m^2).
  double free_area_m2() const {
    return static_cast<double>(coverage_.free_cells()) * p_.coverage.cell_m * p_.coverage.cell_m;
  }

 private:
  const sim::World& world_;
  Params p_;
  sim::CoverageTracker coverage_;
  std::map<std::string, Pose2D> last_pose_;
  double immobile_s_ = 0.0;
  std::uint64_t interactions_ = 0;
  std::map<std::string, std::uint64_t> by_kind_;
};

}  // namespace usar::trials
