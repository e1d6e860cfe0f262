#pragma once

#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/nav_msgsPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/core/log.h"
#include "common/dds/endpoint.h"
#include "hmi_bridge/core/merged_map.h"
#include "hmi_bridge/core/searched_layer.h"
#include "hmi_bridge/node/console_server.h"
#include "hmi_bridge/node/sim_clock.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// The fleet's merged map: the robots' map updates queue here (a DDS thread only appends), the
/// periodic thread merges them and publishes the merged map's changes (rt/usar/map/merged, the
/// console) and, at 1 Hz, the Foxglove grid and rt/map; at the same rate as the map's changes,
/// the fleet's searched area (SearchedLayer: the robots' poses and this map) on
/// rt/usar/searched_area and the console's channel; a WebSocket client that subscribes late
/// gets the whole map, numbered so the next broadcast follows it. Thread-safe. Two locks of its
/// own: `mutex_` (the map and its numbering, held while a broadcast or snapshot goes out, so the
/// two stay in order) and, inside it or alone, `inbox_mutex_` (the queue, taken by the DDS
/// thread for a push only: merging and snapshots take milliseconds, and the DDS thread that
/// delivers every robot's status must not wait for them). Under `mutex_` it calls only leaf
/// locks (SimClock, ConsoleServer).
class MergedMapPublisher {
 public:
  using Clock = std::chrono::steady_clock;

  /// The participant must have RawCdr<MapUpdate_> registered already (the bridge reads map
  /// updates raw, and this writer shares the type name).
  MergedMapPublisher(const Profile& profile, dds::Participant& participant, const SimClock& clock,
                     ConsoleServer& console);

  /// A robot's map update (a DDS thread): queued for the next publish(); false if dropped (the
  /// queue is full: the periodic thread is stalled).
  bool receive(const std::string& source, const GridGeometry& geometry, Tick tick, std::vector<std::uint32_t> cells,
               std::vector<std::int8_t> values);
  /// The world's arena (m): the searched area covers it (a DDS thread).
  void set_arena(double width_m, double height_m);
  /// Merges what arrived and publishes the changes as of `clock`, a full snapshot every
  /// hmi.map_snapshot_period_s; `image`: also the Foxglove grid and rt/map (the periodic thread).
  /// Then the searched area, after a look from `poses` (every robot with a status).
  void publish(Clock::time_point now, SimClock::Now clock, bool image, const std::vector<Pose2D>& poses);
  /// Sends the whole merged map (kChMergedMap) or searched area (kChSearchedArea) to WebSocket
  /// `client` (it just subscribed to `channel`).
  void send_snapshot(std::uint64_t client, std::uint32_t channel);
  /// Bytes the merged map and the searched layer held at the end of the last publish()
  /// (MergedMap::bytes(), SearchedArea::bytes()): FleetState_.map_kib. Any thread.
  std::size_t map_bytes() const { return map_bytes_.load(std::memory_order_relaxed); }

 private:
  struct PendingUpdate {
    std::string source;
    GridGeometry geometry;
    Tick tick = 0;
    std::vector<std::uint32_t> cells;
    std::vector<std::int8_t> values;
  };
  static constexpr std::size_t kMaxInbox = 100000;

  void merge_inbox();  // caller holds mutex_
  void message(bool full, std::uint32_t seq, Tick tick, usar_msgs::msg::dds_::MapUpdate_& out);  // caller holds mutex_
  void publish_images(SimClock::Now clock);  // caller holds mutex_
  /// The searched area as a MapUpdate_ numbered `seq` (source "searched", every value 1): the
  /// cells searched since the last one, or all of them.
  void searched_message(bool full, std::uint32_t seq, Tick tick, usar_msgs::msg::dds_::MapUpdate_& out);  // caller holds mutex_

  const Profile& profile_;
  const SimClock& clock_;
  ConsoleServer& console_;
  dds::Writer<usar_msgs::msg::dds_::MapUpdate_PubSubType> writer_;
  dds::Writer<usar_msgs::msg::dds_::MapUpdate_PubSubType> searched_writer_;
  std::unique_ptr<dds::Writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>> ros_map_;

  std::mutex mutex_;
  MergedMap merged_;
  std::uint32_t seq_ = 0;  ///< of the last published sample
  Clock::time_point last_snapshot_ = Clock::now();
  usar_msgs::msg::dds_::MapUpdate_ sample_;  ///< the periodic thread's sample, reused
  SearchedLayer searched_;
  std::uint32_t searched_seq_ = 0;  ///< of the last published searched-area sample
  bool searched_full_ = true;       ///< the next searched-area sample is a snapshot
  Clock::time_point last_searched_snapshot_ = Clock::now();
  std::optional<std::pair<double, double>> arena_;  ///< set by a DDS thread (inbox_mutex_), used by the periodic one
  std::vector<PendingUpdate> merging_;
  std::atomic<std::size_t> map_bytes_{0};
  log::Throttle bad_input_log_{std::chrono::seconds(10)};  ///< reports of bad map updates, per source

  std::mutex inbox_mutex_;
  std::vector<PendingUpdate> inbox_;  ///< received, not yet merged
  std::uint64_t inbox_dropped_ = 0;
};

}  // namespace usar::bridge
