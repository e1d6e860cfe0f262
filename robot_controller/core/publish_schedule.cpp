#include "robot_controller/core/publish_schedule.h"

namespace usar::controller {

PublishSchedule::PublishSchedule(const ControllerConfig& config, std::size_t index, std::size_t count)
    : config_(config),
      index_(index),
      next_snapshot_(SimTime::from_seconds(config.map.snapshot_period_s * static_cast<double>(index) /
                                           static_cast<double>(count))) {}

MapPublish PublishSchedule::map(const SimTime& stamp, std::uint64_t ticks, const OccupancyGrid& grid) {
  const MapConfig& mc = config_.map;
  if (stamp >= next_snapshot_) {
    snapshot_due_ = true;
    next_snapshot_ = stamp + SimTime::from_seconds(mc.snapshot_period_s);
  }
  if (grid.changes_overflowed() || grid.geometry() != geometry_) snapshot_due_ = true;
  geometry_ = grid.geometry();
  if (snapshot_due_) {
    snapshot_due_ = false;
    return MapPublish::kSnapshot;
  }
  if ((ticks + index_) % static_cast<std::uint64_t>(mc.publish_every_ticks) == 0 && !grid.changes().empty())
    return MapPublish::kIncrement;
  return MapPublish::kNone;
}

bool PublishSchedule::status_due(Tick tick, bool stopped) const {
  const PublishConfig& pc = config_.publish;
  return tick % static_cast<std::uint64_t>(pc.status_every_ticks) == 0 || (pc.status_on_stop && stopped);
}

bool PublishSchedule::candidates_due(Tick tick) const {
  return tick % static_cast<std::uint64_t>(config_.publish.candidates_every_ticks) == 0;
}

}  // namespace usar::controller
