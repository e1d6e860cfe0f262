#include "hmi_bridge/node/bridge_node.h"

#include <usar_idl/mapPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "common/core/log.h"
#include "common/dds/peer_authentication.h"
#include "hmi_bridge/core/periodic_schedule.h"
#include "hmi_bridge/node/bridge_inputs.h"
#include "hmi_bridge/node/client_commands.h"
#include "hmi_bridge/node/command_path.h"
#include "hmi_bridge/node/console_server.h"
#include "hmi_bridge/node/fleet_monitor.h"
#include "hmi_bridge/node/merged_map_publisher.h"
#include "hmi_bridge/node/sim_clock.h"
#include "system/node/node_main.h"

namespace usar::bridge {

// The parts, wired together (the lock order: bridge_node.h). Members in construction order: the
// WebSocket server starts once the parts its callbacks reach exist, the readers after it.
struct BridgeNode::Impl {
  using Clock = std::chrono::steady_clock;

  const Profile& profile;
  // Fast DDS 2.9.1 can leave a handshake unfinished for good: past dds.security.handshake_timeout_s
  // this service exits to be restarted with a new participant (docs/security.md).
  // Before the participant, given to it at its creation: it must hear of every peer from the
  // first (a listener attached later can miss a discovery, and then a stall: docs/security.md).
  dds::PeerAuthentication peers{profile.dds.security, "usar_hmi_bridge",
                                [](const std::string& why) { node::request_restart("hmi", why); }};
  dds::Participant participant;
  // The topics the bridge passes on to WebSocket clients are read with RawCdr type support, so
  // the bytes go out as DDS delivered them (never re-encoded). MapUpdate_ is also written here
  // (the merged map): its raw support must be registered before that writer exists.
  const bool raw_map_type = (participant.register_type<dds::RawCdr<usar_msgs::msg::dds_::MapUpdate_PubSubType>>(), true);
  SimClock clock;
  ConsoleServer console{profile, clock};
  CommandPath commands{profile, participant, clock, console};
  FleetMonitor fleet{participant, console, profile.hmi.paths};
  MergedMapPublisher maps{profile, participant, clock, console};
  ClientCommands client_commands{profile, commands, console};
  std::unique_ptr<BridgeInputs> inputs;
  std::atomic<bool> stopping{false};

  explicit Impl(const Profile& p) : profile(p), participant(p.dds, p.qos, p.time_scale(), "usar_hmi_bridge", peers.listener()) {
    console.start({[this](std::uint64_t client, const foxglove::ClientChannel& ch, std::string_view payload) {
                     client_commands.on_message(client, ch, payload);
                   },
                   [this](std::uint64_t client, std::uint32_t channel) { maps.send_snapshot(client, channel); }});
    inputs = std::make_unique<BridgeInputs>(profile, participant,
                                            BridgeInputs::Targets{clock, console, commands, fleet, maps});
    // After the candidates reader: a lockstep controller that sees the progress writer matched
    // knows this bridge's reader exists, and holds its first tick until then (controller.md).
    commands.start_progress(participant);
  }

  ~Impl() {
    stopping = true;
    console.stop();
    inputs.reset();  // no DDS callback runs after this
  }

  // One iteration of the periodic work (periodic_work(): which publications are due): fleet
  // state, interaction counts and the Foxglove scene, then the merged map, in this order.
  void periodic(Clock::time_point now, std::uint64_t iteration) {
    const PeriodicWork work = periodic_work(iteration, profile.hmi.fleet_rate_hz);
    const CommandPath::Snapshot s = commands.periodic(work);
    if (work.time) console.broadcast_time();
    if (work.fleet) fleet.publish(now, s.clock, s.controlled_robot, maps.map_bytes());
    commands.publish_counts(s.counts, s.clock.time);
    const std::string& frame = profile.ros2.map_frame;
    if (s.scene)
      console.publish(kChVizScene, foxglove::scene_update(s.clock.time, frame, profile.sim.robot.size_m,
                                                          fleet.robot_viz(now, s.controlled_robot), s.victims));
    if (work.tf && console.has_subscribers(kChVizTf))
      console.publish(kChVizTf, foxglove::frame_transforms(s.clock.time, frame, fleet.robot_viz(now, s.controlled_robot)));
    if (work.merged_map) maps.publish(now, s.clock, work.map_image, fleet.poses());
  }

  void run(double max_wall_s) {
    const auto start = Clock::now();
    auto last_print = start;
    std::uint64_t iteration = 0;
    // In lockstep the periodic work is paced by sim time (a lockstep run goes many times faster
    // than real time, and the fleet, map and interaction cadences are the console's, in sim seconds).
    const bool sim_paced = profile.sim.clock.mode == sim::ClockMode::kLockstep;
    // Replies to forwarded commands that got no verdict in time go first, on every pass: their
    // deadlines are in wall time, also in lockstep, where the sim may be held (periodic_pass()).
    while (node::keep_running(stopping, start, max_wall_s)) {
      double sim_s = 0.0;
      if (sim_paced)
        sim_s = clock.wait(std::chrono::milliseconds(50)).seconds();
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const PeriodicPass pass = periodic_pass(sim_paced, sim_s, iteration);
      commands.expire(Clock::now());  // every pass: whether or not sim time moved
      for (iteration = pass.iterations.from; iteration < pass.iterations.to;) periodic(Clock::now(), ++iteration);
      const auto now = Clock::now();
      const double period = profile.hmi.status_print_period_s;
      if (period > 0 && std::chrono::duration<double>(now - last_print).count() >= period) {
        last_print = now;
        for (const auto& line : fleet.status_lines()) log::info("hmi") << line;
      }
    }
  }
};

BridgeNode::BridgeNode(const Profile& p) : impl_(std::make_unique<Impl>(p)) {}
BridgeNode::~BridgeNode() = default;
void BridgeNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void BridgeNode::stop() { impl_->stopping.store(true); }
int BridgeNode::ws_port() const { return impl_->console.ws_port(); }
int BridgeNode::http_port() const { return impl_->console.http_port(); }

}  // namespace usar::bridge
