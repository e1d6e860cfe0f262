#include "sim_service/node/sim_node.h"

#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/handle_key.h"
#include "common/dds/peer_authentication.h"
#include "common/dds/perception_convert.h"
#include "common/lockstep/node/live_barrier.h"
#include "common/lockstep/protocol.h"
#include "system/node/node_main.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/command_intake.h"
#include "sim_service/core/simulation.h"
#include "sim_service/core/tick_output.h"
#include "sim_service/node/ros2_streams.h"
#include "sim_service/node/sim_convert.h"
#include "sim_service/node/state_streams.h"

namespace usar::sim {

namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

struct SimNode::Impl {
  const Profile& profile;
  Simulation sim;
  std::string run_id;
  // A stalled handshake (docs/security.md) is only logged here: a new sim would end the mission;
  // the peer's own watch restarts the peer.
  // Before the participant, given to it at its creation: it must hear of every peer from the
  // first (a listener attached later can miss a discovery, and then a stall: docs/security.md).
  dds::PeerAuthentication peers{profile.dds.security, "usar_sim",
                                [](const std::string& why) { log::warn("sim") << why << "; the peer restarts"; }};
  dds::Participant participant;
  dds::Writer<msg::SimClock_PubSubType> clock_writer{participant, dds::topic::kClock};
  dds::Writer<msg::WorldInfo_PubSubType> world_writer{participant, dds::topic::kWorldInfo};
  dds::Writer<msg::WorldDescription_PubSubType> truth_world_writer{participant, dds::topic::kTruthWorld};
  // Durable in lockstep (the topic table): a recorder whose reader matched moments after this
  // writer matched it (the lockstep start waits for the latter) still gets every tick from the first.
  dds::Writer<msg::GroundTruthRobot_PubSubType> truth_writer{participant, dds::topic::kTruthRobots};
  dds::Writer<msg::SensorFrame_PubSubType> sensor_writer{participant, dds::topic::kSensors};
  /// What each tick's output carries (the clock, which states on which stream): the core decides.
  TickOutput output{profile.sim, sim.robot_count()};
  StateStreams states{participant, output.batched()};  ///< actuator states, where `output` routes them
  using CommandReader = dds::Reader<msg::VelocityCommand_PubSubType>;
  std::unique_ptr<CommandReader> cmd_reader;  ///< default profile: every robot's commands
  /// Secure profile: one reader per robot, in that robot's partition (docs/security.md).
  std::vector<std::unique_ptr<CommandReader>> robot_cmd_readers;
  std::unique_ptr<Ros2Streams> ros2;  ///< profile ros2.enabled

  // Commands and their DDS deadline lapses arrive on Fast DDS's threads, pass the intake (the
  // secure profile's partition rule, the loop probe) and wait there; the loop takes them between ticks.
  std::mutex inbox_mutex;
  std::condition_variable inbox_cv;
  std::string loop_probe_csv;  ///< ./usar bench loop (usar_sim --loop-probe FILE)
  CommandIntake intake;        ///< under inbox_mutex
  std::vector<PendingCommand> batch;  ///< the loop's: the commands of the tick being drained
  std::atomic<bool> stopping{false};
  /// Lockstep: the barrier and the operator gate, waiting on live peers (it waits on this inbox).
  std::unique_ptr<lockstep::node::LiveBarrier> live;

  // Reused message buffers (no allocation in steady state beyond DDS's own).
  Perception perception;
  msg::SensorFrame_ frame;
  msg::GroundTruthRobot_ truth_msg;
  msg::SimClock_ clock_msg;
  std::vector<Pose2D> perceived_poses;

  Impl(const Profile& p, std::string probe_csv)
      : profile(p),
        sim(make_world(p.world), p.sim, p.world.camera_occluded_by_obstacles),
        run_id(sim.world().name + "-" + std::to_string(Clock::now().time_since_epoch().count() % 1000000)),
        participant(p.dds, p.qos, p.time_scale(), "usar_sim", peers.listener()),
        loop_probe_csv(std::move(probe_csv)),
        intake(sim.robot_count(), !loop_probe_csv.empty()) {
    batch.reserve(1024);
    perceived_poses.resize(sim.robot_count());
    CommandReader::Options opts;
    if (p.sim.clock.mode == ClockMode::kLockstep) {
      live = std::make_unique<lockstep::node::LiveBarrier>(
          participant, live_settings(), inbox_mutex, inbox_cv,
          [this](lockstep::Barrier& b) {
            for (const auto& c : intake.pending()) b.answer(static_cast<std::size_t>(c.robot), c.tick);
          },
          [this] { return stopping.load() || node::shutdown_requested(); });
      opts.on_match_status = live->command_match();
    }
    opts.on_deadline_missed = [this](const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& st) {
      on_deadline_missed(st);
    };
    if (participant.secure()) {
      // Each robot's commands only from its own partition, which only the controller identity
      // hosting it may write to; a sample there naming another robot is refused (CommandIntake).
      for (std::size_t i = 0; i < sim.robot_count(); ++i) {
        CommandReader::Options own = opts;
        own.partitions = {dds::robot_partition(sim.robot_id(i))};
        own.on_sample = [this, i](const msg::VelocityCommand_& c, const auto& info) { on_command(c, info, i); };
        robot_cmd_readers.push_back(std::make_unique<CommandReader>(participant, dds::topic::kCmdVel, own));
      }
    } else {
      opts.on_sample = [this](const msg::VelocityCommand_& c, const auto& info) { on_command(c, info, std::nullopt); };
      cmd_reader = std::make_unique<CommandReader>(participant, dds::topic::kCmdVel, opts);
    }
    if (p.ros2.enabled) ros2 = std::make_unique<Ros2Streams>(participant, sim, p.ros2.map_frame);
  }

  // The readers go first: their listeners (Fast DDS's threads) use the members declared after
  // them (the intake and its mutex, the barrier), which would otherwise be destroyed before them.
  ~Impl() {
    cmd_reader.reset();
    robot_cmd_readers.clear();
    live.reset();
  }

  lockstep::node::LiveBarrier::Settings live_settings() const {
    lockstep::node::LiveBarrier::Settings s;
    for (std::size_t i = 0; i < sim.robot_count(); ++i) s.robots.push_back(sim.robot_id(i));
    s.timeout_s = profile.sim.clock.lockstep_timeout_s;
    s.wedged_s = profile.sim.clock.lockstep_wedged_s;
    s.operators = profile.sim.clock.lockstep_operators;
    s.operator_every_ticks = profile.sim.clock.lockstep_operator_every_ticks;
    return s;
  }

  // `partition_robot`: the robot whose partition the sample came through (secure profile).
  void on_command(const msg::VelocityCommand_& c, const eprosima::fastdds::dds::SampleInfo& info,
                  std::optional<std::size_t> partition_robot) {
    const auto read_at = Clock::now();
    const IncomingCommand in = to_incoming(c, sim.index_of(c.robot_id()), partition_robot, info, read_at);
    IntakeResult result;
    std::uint64_t refused = 0;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex);
      result = intake.receive(in);
      refused = intake.refused_partition_total();
      if (live && result.verdict == IntakeVerdict::kAccepted && in.robot >= 0)
        live->answered(static_cast<std::size_t>(in.robot), info.publication_handle);
    }
    if (result.verdict == IntakeVerdict::kAccepted) {
      inbox_cv.notify_one();
    } else if (result.verdict == IntakeVerdict::kRefusedPartitionFirst) {
      log::warn("sim") << "velocity command for '" << c.robot_id() << "' arrived through "
                       << dds::robot_partition(sim.robot_id(*partition_robot))
                       << ", the partition of another robot: refused (a controller commands only its own robots; "
                       << refused << " refused so far, logged once per partition)";
    } else if (result.verdict == IntakeVerdict::kUnknownRobot) {
      log::warn("sim") << "velocity command for unknown robot '" << c.robot_id() << "' ignored";
    }  // kRefusedPartition: counted, logged once per partition
  }

  // Fast DDS's thread: a robot's commands missed their (wall-clock) deadline.
  void on_deadline_missed(const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& st) {
    bool noted = false;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex);
      noted = intake.deadline_missed(dds::handle_key(st.last_instance_handle));
    }
    if (noted) inbox_cv.notify_one();
  }

  // The loop's thread: counts the lapses and publishes the robots' state now, so
  // a lapse is visible before the sim-time rule (command_timeout_s) stops the robot.
  void report_deadline_misses(std::vector<int>& notes) {
    if (notes.empty()) return;
    states.begin(sim.tick());
    for (const int i : notes) {
      const auto r = static_cast<std::size_t>(i);
      sim.note_deadline_missed(r);
      const ActuatorState& a = sim.actuator(r);
      if (a.deadline_misses == 1 || a.deadline_misses % 100 == 0)
        log::warn("sim") << sim.robot_id(r) << ": velocity commands missed their DDS deadline (" << a.deadline_misses
                         << " time(s)); a safe stop follows " << format_number(profile.sim.command_timeout_s)
                         << " s of sim time after the last command";
      states.write(output.lapse(), sim.robot_id(r), sim.tick(), sim.now(), a);
    }
    states.flush();
    notes.clear();
  }

  void publish_world() {
    world_writer.write(to_world_info(sim, profile, run_id));
    truth_world_writer.write(to_world_description(sim.world(), run_id, world_to_yaml(sim.world())));
  }

  void publish_tick(double achieved_rate) {
    const Tick tick = sim.tick();
    states.begin(tick);
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      sim.perceive(i, perception);
      perceived_poses[i] = perception.pose;
      dds::fill_frame(sim.robot_id(i), perception, frame);
      if (!loop_probe_csv.empty()) {
        std::lock_guard<std::mutex> lock(inbox_mutex);
        intake.frame_written(i, tick, Clock::now());
      }
      sensor_writer.write(frame);
      states.write(output.state(i, tick, sim.actuator(i)), sim.robot_id(i), tick, sim.now(), sim.actuator(i));
      fill_truth(sim.robot_id(i), tick, sim.truth(i), truth_msg);
      truth_writer.write(truth_msg);
      if (ros2) ros2->write_robot(i, perception);
    }
    states.flush();
    const std::uint64_t timeouts = live ? live->timeouts() : 0;
    if (output.clock(tick, timeouts)) {
      fill_clock(tick, sim.now(), profile, achieved_rate, timeouts, run_id, clock_msg);
      clock_writer.write(clock_msg);
    }
    if (ros2) ros2->write_clock_and_tf(sim.now(), perceived_poses);
  }

  void drain_commands() {
    std::vector<int> notes;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex);
      intake.take_commands(batch);
      intake.take_deadline_notes(notes);
    }
    report_deadline_misses(notes);
    for (const auto& c : batch) {
      auto result = sim.command(static_cast<std::size_t>(c.robot), c.v, c.tick);
      if (result.verdict != CommandVerdict::kAccepted)
        log::debug("sim") << sim.robot_id(static_cast<std::size_t>(c.robot)) << ": " << result.reason;
    }
  }

  // Lockstep start: republish tick 0 until every controller has answered it,
  // so the run does not begin with a string of timeouts while processes start.
  void wait_for_controllers() {
    const auto start = Clock::now();
    const double startup_s = lockstep::start_timeout_s(profile.sim.clock.lockstep_timeout_s);
    log::info("sim") << "lockstep: waiting for " << sim.robot_count() << " controller(s) to answer tick 0";
    while (!stopping.load() && !node::shutdown_requested()) {
      const bool recorders = truth_writer.matched() >= profile.sim.clock.lockstep_truth_readers;
      publish_tick(0.0);
      if (live->start(sim.tick(), 0.5)) {
        const bool operators = live->operators_ready(0);  // also with no operators
        // The operators too: an operator's view of tick 0 needs the intervention service's
        // alerts of it, and a service whose readers matched after tick 0 went out gets it only
        // from these repeats.
        if (recorders && operators) {
          log::info("sim") << "lockstep: every controller answered" << (live->operators_enabled() ? ", every operator ready" : "")
                           << "; running";
          return;
        }
        // Every controller answered, a recorder or an operator is not there yet: republish tick 0
        // every 50 ms, not in a loop as fast as the answers come back (that flooded every reader
        // of frames).
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      if (std::chrono::duration<double>(Clock::now() - start).count() > startup_s) {
        log::warn("sim") << "lockstep: " << live->missing() << " controller(s) silent after "
                         << format_number(startup_s) << " s; starting anyway (their ticks will time out)";
        return;
      }
    }
  }

  void write_loop_probe() {
    std::lock_guard<std::mutex> lock(inbox_mutex);
    const LoopProbe& probe = *intake.loop_probe();
    std::ofstream out(loop_probe_csv);
    probe.write_csv(out);
    out.close();
    if (!out) throw std::runtime_error("could not write the loop probe's samples to '" + loop_probe_csv + "'");
    log::info("sim") << "loop probe: " << probe.samples().size() << " frames answered, "
                     << probe.unanswered_frames() << " unanswered, " << probe.unpaired_commands()
                     << " commands unpaired; written to " << loop_probe_csv;
  }

  void run(double max_wall_s) {
    const bool lockstep = profile.sim.clock.mode == ClockMode::kLockstep;
    log::info("sim") << "world '" << sim.world().name << "': " << sim.world().obstacles.size() << " obstacles, "
                     << sim.world().victims.size() << " victims, " << sim.robot_count() << " robots; clock "
                     << (lockstep ? "lockstep" : "real time x" + format_number(profile.sim.clock.speed));
    publish_world();
    if (lockstep) wait_for_controllers();
    const auto start = Clock::now();
    const double period = profile.sim.clock.tick_s / profile.sim.clock.speed;
    const auto tick_wall = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    auto next = start;
    double rate = 0.0;
    const SimTime max_sim = SimTime::from_seconds(profile.sim.clock.max_duration_s);
    bool finished = false;
    while (node::keep_running(stopping, start, max_wall_s)) {
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      if (profile.sim.clock.max_duration_s > 0 && sim.now() >= max_sim) {
        finished = true;
        break;
      }
      if (wall > 0) rate = sim.now().seconds() / wall;
      if (!(lockstep && sim.tick() == 0)) publish_tick(rate);  // tick 0 went out while waiting
      if (lockstep) {
        live->wait(sim.tick());
      } else {
        next += tick_wall;
        std::unique_lock<std::mutex> lock(inbox_mutex);
        std::vector<int> notes;
        while (!stopping.load() && !node::shutdown_requested() && Clock::now() < next) {
          inbox_cv.wait_until(lock, std::min(next, Clock::now() + std::chrono::milliseconds(50)));
          if (intake.has_deadline_notes()) {
            intake.take_deadline_notes(notes);
            lock.unlock();
            report_deadline_misses(notes);
            lock.lock();
          }
        }
        // Late by more than a tick (the loop was not scheduled: a loaded host), continue from now.
        // Catching up would run ticks back to back: their frames get no answer before the next
        // step, so sim time passes without commands and the command timeout stops healthy robots
        // (docs/simulation.md, "Clocks"; measured: safe stops of every robot after 0.4-0.7-s stalls).
        if (Clock::now() > next + tick_wall) next = Clock::now();
      }
      drain_commands();
      sim.step();
    }
    // A run that ended by itself lets reliable readers (metrics, trials, tests)
    // receive its last tick before the writers go (not on a stop request: the
    // launcher's grace period is for shutting down, not for waiting on peers).
    if (finished) {
      const eprosima::fastrtps::Duration_t grace(1, 500000000);
      truth_writer.native()->wait_for_acknowledgments(grace);
      states.wait_for_acknowledgments(grace);
    }
    if (!loop_probe_csv.empty()) write_loop_probe();
    std::uint64_t refused = 0, unknown = 0;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex);
      refused = intake.refused_partition_total();
      unknown = intake.unknown_robot_total();
    }
    log::info("sim") << "stopped at tick " << sim.tick() << " (" << format_number(sim.now().seconds())
                     << " s sim time, " << (live ? live->timeouts() : 0) << " lockstep timeouts"
                     << (live && live->operators_enabled()
                             ? ", " + std::to_string(live->operator_timeouts()) + " of them operators'"
                             : "")
                     << (participant.secure() ? ", " + std::to_string(refused) +
                                                    " velocity commands refused for naming another robot than "
                                                    "their partition's"
                                              : "")
                     << (unknown > 0 ? ", " + std::to_string(unknown) + " velocity commands for unknown robots ignored" : "")
                     << ")";
  }
};

SimNode::SimNode(const Profile& profile, std::string loop_probe_csv)
    : impl_(std::make_unique<Impl>(profile, std::move(loop_probe_csv))) {}
SimNode::~SimNode() = default;
void SimNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void SimNode::stop() {
  impl_->stopping.store(true);
  impl_->inbox_cv.notify_all();
}

}  // namespace usar::sim
