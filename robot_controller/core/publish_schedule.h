#pragma once

#include <cstdint>

#include "common/core/occupancy_grid.h"
#include "common/core/sim_time.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// What a robot's tick publishes of its map.
enum class MapPublish {
  kNone,       ///< nothing: the grid keeps accumulating its changes
  kSnapshot,   ///< the whole grid
  kIncrement,  ///< the cells changed since the last update
};

/// When one robot's outputs are published (controller.map, controller.publish): the node asks
/// once per tick and only converts and writes. No middleware; called in the control loop (never
/// throws, never allocates).
class PublishSchedule {
 public:
  /// Robot `index` of `count` hosted in one process: the robots' snapshots are staggered over
  /// the snapshot period, and their increments by their index.
  PublishSchedule(const ControllerConfig& config, std::size_t index, std::size_t count);

  /// The map publication of the tick stamped `stamp`, the robot's `ticks`-th (from 0) since the
  /// controller started; `grid`: its map after the tick. A snapshot is due every
  /// map.snapshot_period_s of sim time, after a new run (force_snapshot()), when the grid's change
  /// list overflowed or its geometry changed; otherwise an increment every map.publish_every_ticks
  /// ticks that have changes.
  MapPublish map(const SimTime& stamp, std::uint64_t ticks, const OccupancyGrid& grid);
  /// The next map publication is a snapshot (a new simulation run).
  void force_snapshot() { snapshot_due_ = true; }

  /// Whether tick `tick` publishes a status: every publish.status_every_ticks of the sim's ticks
  /// (the same ticks for every robot) and, with publish.status_on_stop, whenever it stopped.
  bool status_due(Tick tick, bool stopped) const;
  /// Whether tick `tick` publishes its victim candidates: every publish.candidates_every_ticks.
  bool candidates_due(Tick tick) const;

 private:
  const ControllerConfig& config_;
  std::uint64_t index_;
  bool snapshot_due_ = true;
  GridGeometry geometry_;  ///< of the last map asked about (a new grid starts with a snapshot)
  SimTime next_snapshot_;
};

}  // namespace usar::controller
