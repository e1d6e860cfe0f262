#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/core/occupancy_grid.h"
#include "common/core/perception.h"
#include "common/core/robot_status.h"
#include "common/core/sim_time.h"
#include "common/core/victims.h"
#include "common/lockstep/progress_gate.h"
#include "common/lockstep/view_completeness.h"
#include "hmi_bridge/core/merged_map.h"
#include "trials/core/operator_model.h"

namespace usar::trials {

/// What the operator console shows, as the simulated operator (usar_operator) last saw it,
/// fed with decoded messages, one call per sample; and the view the model decides on. Plain
/// C++, not thread-safe: the node calls it under one mutex.
///
/// In lockstep (constructed with a Lockstep) it also tracks what has arrived of each decision
/// tick (ViewCompleteness) and which commands were answered; its map is then merged from the
/// robots' own updates, so a full snapshot adds to it instead of replacing it.
class OperatorConsole {
 public:
  /// The robots' publishing rates the view's completeness follows (controller.publish).
  struct Lockstep {
    int status_every_ticks = 1;
    int candidates_every_ticks = 1;
  };

  /// Real time without `lockstep`; in lockstep with it.
  explicit OperatorConsole(std::optional<Lockstep> lockstep = std::nullopt);

  /// The sim's clock (sim time now).
  void on_clock(SimTime now);
  /// The world's public description: the arena (m) and the team.
  void on_world(double width_m, double height_m, std::vector<std::string> robot_ids);
  void on_status(RobotStatus s);
  /// The bridge's fleet state for one robot; robots without a status yet are skipped. Real time
  /// only: in lockstep a robot is online when its status of the decision tick is here (the view
  /// is complete), not by the bridge's wall clock.
  void on_fleet(const std::string& robot_id, bool online);
  /// An alert record numbered `sequence` by its writer; a resolved alert leaves the view.
  void on_alert(std::uint64_t sequence, const AlertView& alert, bool resolved);
  /// An alert left the writer's retention window (its record `sequence` was unregistered).
  void on_alert_gone(std::uint64_t sequence);
  void on_victim(std::uint64_t sequence, const RegistryRecord& r);
  void on_victim_gone(std::uint64_t sequence);
  void on_registry_progress(const lockstep::Progress& p);
  void on_alert_progress(const lockstep::Progress& p);
  /// A map update: in real time the bridge's merged map (a full snapshot starts it afresh),
  /// in lockstep robot `source`'s own update number `seq`.
  void on_map(const std::string& source, std::uint32_t seq, bool full_snapshot, const GridGeometry& g, Tick tick,
              const std::vector<std::uint32_t>& cells, const std::vector<std::int8_t>& values);
  /// A camera frame of `robot_id` at `tick` (what the vision panel shows of it).
  void on_frame(const std::string& robot_id, Tick tick, std::vector<Blob> blobs);
  /// A reply to one of this operator's commands.
  void on_reply(const std::string& command_id, bool accepted);

  bool have_world() const { return have_world_; }
  const std::vector<std::string>& robot_ids() const { return robot_ids_; }
  SimTime now() const { return now_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

  /// The view the model decides on: the robots in the world's order, the open alerts, the
  /// victims, the merged map's grey and black cells at `cell_m` resolution (m), and the
  /// camera blobs of `attended` ("" = none).
  OperatorView view(double cell_m, const std::string& attended) const;

  /// Real time: the vision panel turns to `attended`'s camera. True if it switched (the
  /// frames it showed before are gone; the node re-keys its camera reader).
  bool watch(const std::string& attended);

  /// Lockstep: whether the view of tick `d` with `attended`'s camera is complete.
  bool view_complete(Tick d, const std::string& attended) const;
  /// Lockstep: what the view of tick `d` still lacks, for a log line.
  std::string view_missing(Tick d, const std::string& attended) const;
  /// Lockstep: takes the reply to `command_id`; false if none has arrived.
  bool take_reply(const std::string& command_id);
  /// Lockstep: forgets the replies of a decision tick's commands (also late ones).
  void clear_replies() { replied_.clear(); }

 private:
  const bool lockstep_;
  SimTime now_;
  bool have_world_ = false;
  double width_ = 20.0, height_ = 20.0;
  std::vector<std::string> robot_ids_;
  std::map<std::string, RobotView> robots_;
  std::map<std::uint64_t, AlertView> alerts_;  ///< open (raised or acknowledged)
  std::map<std::uint32_t, VictimView> victims_;
  std::unique_ptr<bridge::MergedMap> map_ = std::make_unique<bridge::MergedMap>();
  Tick map_tick_ = 0;
  std::map<std::string, std::vector<Blob>> blobs_;
  std::string watching_;  ///< whose camera the vision panel shows (real time)
  std::uint64_t accepted_ = 0, rejected_ = 0;
  std::unique_ptr<lockstep::ViewCompleteness> complete_;  ///< lockstep only
  std::set<std::string> replied_;  ///< lockstep: command ids answered, until the loop takes them
};

}  // namespace usar::trials
