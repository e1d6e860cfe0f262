#include "hmi_bridge/node/merged_map_publisher.h"

#include "common/dds/convert.h"
#include "hmi_bridge/core/foxglove/viz.h"
#include "hmi_bridge/core/periodic_schedule.h"

namespace usar::bridge {
namespace {

// Full map snapshots can be large: sent from Fast DDS's own thread.
dds::Writer<usar_msgs::msg::dds_::MapUpdate_PubSubType>::Options asynchronous() {
  dds::Writer<usar_msgs::msg::dds_::MapUpdate_PubSubType>::Options o;
  o.asynchronous = true;
  return o;
}

}  // namespace

MergedMapPublisher::MergedMapPublisher(const Profile& profile, dds::Participant& participant, const SimClock& clock,
                                       ConsoleServer& console)
    : profile_(profile),
      clock_(clock),
      console_(console),
      writer_(participant, dds::topic::kMergedMap, asynchronous()),
      searched_writer_(participant, dds::topic::kSearchedArea, asynchronous()),
      merged_(profile.controller.map.black_threshold),
      searched_(profile.hmi.searched) {
  if (profile.ros2.enabled)
    ros_map_ = std::make_unique<dds::Writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>>(participant, dds::topic::kRosMap);
}

bool MergedMapPublisher::receive(const std::string& source, const GridGeometry& geometry, Tick tick,
                                 std::vector<std::uint32_t> cells, std::vector<std::int8_t> values) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (inbox_.size() >= kMaxInbox) {  // the periodic thread is stalled: lose hits, not memory
    ++inbox_dropped_;
    return false;
  }
  inbox_.push_back({source, geometry, tick, std::move(cells), std::move(values)});
  return true;
}

void MergedMapPublisher::set_arena(double width_m, double height_m) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  arena_ = std::make_pair(width_m, height_m);
}

void MergedMapPublisher::merge_inbox() {
  std::uint64_t dropped = 0;
  std::optional<std::pair<double, double>> arena;
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    merging_.swap(inbox_);
    std::swap(dropped, inbox_dropped_);
    arena = arena_;
  }
  if (arena) {
    const auto before = searched_.geometry();
    searched_.set_arena(arena->first, arena->second);
    if (!before || !(*before == *searched_.geometry())) searched_full_ = true;  // a new layer: start with a snapshot
  }
  if (dropped > 0) log::warn("hmi") << dropped << " map updates dropped: more than " << kMaxInbox << " waited to be merged";
  for (const auto& u : merging_)
    if (!merged_.apply(u.geometry, u.tick, u.cells, u.values))
      if (std::uint64_t held = 0; bad_input_log_.allow("map/" + u.source, &held))
        log::warn("hmi") << "map update from " << u.source << " has a different geometry; ignored"
                         << (held ? " (and " + std::to_string(held) + " more since the last report)" : std::string());
  merging_.clear();
}

// The merged map as a MapUpdate_ numbered `seq` into `out`: what changed since the last one, or everything.
void MergedMapPublisher::message(bool full, std::uint32_t seq, Tick tick, usar_msgs::msg::dds_::MapUpdate_& out) {
  out.source("merged");
  out.tick(tick);
  out.seq(seq);
  out.full_snapshot(full);
  if (const auto& g = merged_.geometry()) out.info(dds::to_msg(*g));
  if (full)
    merged_.snapshot(tick, out.cells(), out.values());
  else
    merged_.take_changes(tick, out.cells(), out.values());
}

void MergedMapPublisher::publish(Clock::time_point now, SimClock::Now clock, bool image,
                                 const std::vector<Pose2D>& poses) {
  std::lock_guard<std::mutex> lock(mutex_);  // held until the sample is sent (see send_snapshot)
  merge_inbox();
  if (merged_.geometry()) {
    const bool full = full_snapshot_due(now - last_snapshot_, profile_.hmi.map_snapshot_period_s);
    if (full) last_snapshot_ = now;
    // seq counts published samples only (map.idl: a gap means a lost sample, resync).
    message(full, seq_ + 1, clock.tick, sample_);
    if (full || !sample_.cells().empty()) {
      ++seq_;
      writer_.write(sample_);
      console_.forward<usar_msgs::msg::dds_::MapUpdate_PubSubType>(kChMergedMap, sample_, false);
    }
    if (image) publish_images(clock);
  }
  map_bytes_.store(merged_.bytes() + (searched_.area() ? searched_.area()->bytes() : 0), std::memory_order_relaxed);
  if (!searched_.geometry()) return;
  searched_.look(merged_, clock.tick, poses);
  const bool searched_full =
      searched_full_ || full_snapshot_due(now - last_searched_snapshot_, profile_.hmi.map_snapshot_period_s);
  if (searched_full) last_searched_snapshot_ = now;
  searched_full_ = false;
  searched_message(searched_full, searched_seq_ + 1, clock.tick, sample_);
  if (searched_full || !sample_.cells().empty()) {
    ++searched_seq_;
    searched_writer_.write(sample_);
    console_.forward<usar_msgs::msg::dds_::MapUpdate_PubSubType>(kChSearchedArea, sample_, false);
  }
}

void MergedMapPublisher::searched_message(bool full, std::uint32_t seq, Tick tick,
                                          usar_msgs::msg::dds_::MapUpdate_& out) {
  out.source("searched");
  out.tick(tick);
  out.seq(seq);
  out.full_snapshot(full);
  out.info(dds::to_msg(*searched_.geometry()));
  searched_.take_changes(out.cells(), out.values());
  if (full) searched_.snapshot(out.cells(), out.values());
}

void MergedMapPublisher::publish_images(SimClock::Now clock) {
  const SimTime t = clock.time;
  if (console_.has_subscribers(kChVizMap))
    console_.publish(kChVizMap, foxglove::grid(t, profile_.ros2.map_frame, merged_.display(clock.tick, 0.1)));
  if (!ros_map_) return;
  const auto img = merged_.display(clock.tick, merged_.geometry()->resolution);
  nav_msgs::msg::dds_::OccupancyGrid_ g;
  g.header_().stamp_(dds::to_msg(t));
  g.header_().frame_id_(profile_.ros2.map_frame);
  g.info_().map_load_time_(dds::to_msg(t));
  g.info_().resolution_(static_cast<float>(img.resolution));
  g.info_().width_(img.width);
  g.info_().height_(img.height);
  g.info_().origin_().position_().x_(img.origin_x);
  g.info_().origin_().position_().y_(img.origin_y);
  g.info_().origin_().orientation_().w_(1.0);
  g.data_().resize(img.classes.size());
  for (std::size_t i = 0; i < img.classes.size(); ++i) g.data_()[i] = ros_occupancy(img.classes[i]);
  ros_map_->write(g);
}

void MergedMapPublisher::send_snapshot(std::uint64_t client, std::uint32_t channel) {
  // Numbered like the last broadcast, so the next broadcast (+1) follows it for this client and
  // the others see no gap; the updates still in the inbox follow in that broadcast.
  std::lock_guard<std::mutex> lock(mutex_);
  usar_msgs::msg::dds_::MapUpdate_ m;
  if (channel == kChSearchedArea) {
    if (!searched_.geometry()) return;
    m.source("searched");
    m.tick(clock_.now().tick);
    m.seq(searched_seq_);
    m.full_snapshot(true);
    m.info(dds::to_msg(*searched_.geometry()));
    // Cells searched since the last broadcast are in it too: the next broadcast repeats them (harmless).
    searched_.snapshot(m.cells(), m.values());
  } else {
    message(true, seq_, clock_.now().tick, m);
  }
  console_.publish_to(client, channel, to_cdr<usar_msgs::msg::dds_::MapUpdate_PubSubType>(m));
}

}  // namespace usar::bridge
