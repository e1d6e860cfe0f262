#include "hmi_bridge/node/command_path.h"

#include <map>
#include <utility>
#include <variant>

#include "common/core/log.h"
#include "common/core/overloaded.h"
#include "hmi_bridge/convert/bridge_convert.h"
#include "hmi_bridge/node/journal_open.h"

namespace usar::bridge {
namespace {

CommandGateway::Options gateway_options(const Profile& p) {
  CommandGateway::Options o;
  o.reply_timeout_s = p.hmi.reply_timeout_s;
  o.command_ids = static_cast<std::size_t>(p.hmi.command_ids);
  o.verdicts_per_operator = static_cast<std::size_t>(p.hmi.verdicts_per_operator);
  o.joystick_idle_s = p.controller.teleop.joystick_timeout_s;
  o.limits.max_command_bytes = static_cast<std::size_t>(p.hmi.max_command_bytes);
  o.limits.max_waypoints = static_cast<std::size_t>(p.hmi.max_waypoints_per_command);
  o.lockstep = p.sim.clock.mode == sim::ClockMode::kLockstep;
  // Lockstep: a forward whose recipient is alive (its reader matched, no supervisor said its
  // process is not running) waits for its verdict as long as a lockstep peer is waited for, so
  // the operator's outcomes do not depend on the machine's load; a gone one gets
  // hmi.reply_timeout_s (a controller killed just after the forward: launcher_faults_lockstep_test).
  if (o.lockstep) o.live_reply_wait_s = p.sim.clock.lockstep_wedged_s;
  return o;
}

OperatorIntake::Options intake_options(const Profile& p) {
  OperatorIntake::Options o;
  o.rate_limit = p.hmi.rate_limit;
  o.lockstep = p.sim.clock.mode == sim::ClockMode::kLockstep;
  return o;
}

}  // namespace

CommandPath::CommandPath(const Profile& profile, dds::Participant& participant, const SimClock& clock,
                         ConsoleServer& console)
    : clock_(clock),
      console_(console),
      reply_writer_(participant, dds::topic::kOpReplies),
      interaction_writer_(participant, dds::topic::kInteractions),
      gateway_(gateway_options(profile)),
      registry_(profile, participant, console),
      inbox_(intake_options(profile)) {
  for (const auto& id : profile.robot_ids()) knowledge_.robot_seen(id);
  // The mission's journal: restored, then republished for consoles (a new writer has no history).
  journal_ = open_bridge_journal(profile, gateway_, registry_.registry());
  for (const auto& [id, r] : registry_.registry().records()) registry_.publish_victim(id, knowledge_);
  publish_counts(gateway_.counter().snapshot(), clock_.now().time);
  // Last: from here on their match events reach the gateway (docs/operator-api.md, "After a controller starts").
  fwd_joystick_ = route_writer<msg::JoystickCommand_PubSubType>(participant, dds::topic::kRobotJoystick, Route::kJoystick);
  fwd_waypoints_ = route_writer<msg::WaypointCommand_PubSubType>(participant, dds::topic::kRobotWaypoints, Route::kWaypoints);
  fwd_behaviour_ = route_writer<msg::BehaviourCommand_PubSubType>(participant, dds::topic::kRobotBehaviour, Route::kBehaviour);
  fwd_mode_ = route_writer<msg::ModeCommand_PubSubType>(participant, dds::topic::kRobotMode, Route::kMode);
  fwd_estop_ = route_writer<msg::EmergencyStop_PubSubType>(participant, dds::topic::kRobotEstop, Route::kEstop);
  fwd_alert_ = route_writer<msg::AlertCommand_PubSubType>(participant, dds::topic::kInterventionCommands, Route::kIntervention);
  worker_ = std::thread([this] { run(); });
}

CommandPath::~CommandPath() {
  inbox_.stop();
  worker_.join();
}

template <class PubSubT>
std::unique_ptr<dds::Writer<PubSubT>> CommandPath::route_writer(dds::Participant& participant, std::string_view topic,
                                                                Route route) {
  typename dds::Writer<PubSubT>::Options o;
  o.on_match_status = [this, route](const eprosima::fastdds::dds::PublicationMatchedStatus& s) { route_matched(route, s); };
  return std::make_unique<dds::Writer<PubSubT>>(participant, topic, std::move(o));
}

void CommandPath::route_matched(Route route, const eprosima::fastdds::dds::PublicationMatchedStatus& s) {
  if (s.current_count_change == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  execute(gateway_.reader_changed(route, participant_of(s.last_subscription_handle), s.current_count_change > 0),
          clock_.now());
}

void CommandPath::handle(const OperatorCommand& c, std::uint64_t ws_client) { inbox_.push(IntakeItem{c, ws_client, {}}); }

void CommandPath::malformed(const CommandHeader& h, const std::string& why) {
  inbox_.push(IntakeItem{MalformedCommand{h, why}, 0, {}});
}

void CommandPath::verdict(const Reply& r) { inbox_.verdict(r); }

// The command thread: each round (CommandInbox::next), the new status publishers and the verdicts
// that came, then one message of each operator with one waiting (OperatorIntake::round), decided
// under the lock and journaled once before any of their actions goes out.
void CommandPath::run() {
  while (auto round = inbox_.next()) {
    auto& [knowledge, statuses, verdicts, items, silent] = *round;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto clock = clock_.now();
    const auto now = Clock::now();
    // What the fleet said first: the round's commands are decided with it.
    std::vector<RegistryChanges> found;  // per candidate batch, as it stood after that batch
    for (auto& k : knowledge) learn(k, found);
    GatewayActions actions;
    auto append = [&](GatewayActions a) {
      for (auto& x : a) actions.push_back(std::move(x));
    };
    for (const auto& [robot, publisher] : statuses) {
      knowledge_.robot_seen(robot);
      append(gateway_.status_from(robot, publisher));
    }
    for (const Reply& v : verdicts) append(gateway_.verdict(v, now));
    for (const IntakeItem& item : items) {
      const std::size_t held = gateway_.routes().held();
      append(gateway_.handle(item, knowledge_, registry_.registry(), registry_.decision_time(clock.time), now));
      if (gateway_.routes().held() > held)
        if (const auto* c = std::get_if<OperatorCommand>(&item.message))
          log::info("hmi") << "holding " << kind_name(kind_of(*c)) << " '" << header(*c).command_id << "' for "
                           << header(*c).robot_id << " until its controller's reader matched ("
                           << gateway_.routes().held() << " held)";
    }
    gateway_.refused_silently(silent);
    if (!found.empty()) {
      // Write-ahead, as for commands (and in the same write as the round's decisions): new victims
      // the robots found are journaled before anyone sees them, so a kill -9 between the two
      // cannot make a restart give their ids and revisions to others.
      journal_changes();
      for (const auto& changes : found) registry_.publish_changes(changes, knowledge_);
    }
    execute(actions, clock);  // its journal write has nothing left to add for the candidates
  }
}

void CommandPath::learn(KnowledgeUpdate& k, std::vector<RegistryChanges>& found) {
  std::visit(Overloaded{[&](WorldUpdate& w) {
                          knowledge_.set_arena(w.width, w.height);
                          for (const auto& r : w.robots) knowledge_.robot_seen(r);
                        },
                        [&](AlertKnowledge& a) { knowledge_.set_alert(std::move(a)); },
                        [&](AlertGone& g) { knowledge_.forget_alert(g.id); },
                        [&](RobotKnowledge& r) { knowledge_.set_behaviours(std::move(r)); },
                        [&](CandidateBatch& c) {
                          found.push_back(registry_.on_candidates(c.robot, c.tick, std::move(c.candidates), c.received));
                        }},
             k);
}

void CommandPath::refuse_message(const std::string& operator_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  gateway_.refuse_message(operator_id);
}

std::string CommandPath::selected_by(const std::string& operator_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return gateway_.selected_by(operator_id);
}

std::string CommandPath::controlled_robot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return gateway_.controlled_robot();
}

std::size_t CommandPath::max_command_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return gateway_.limits().max_command_bytes;
}

void CommandPath::robot_status(const std::string& robot_id, const ParticipantKey& publisher) {
  inbox_.status(robot_id, publisher);
}

// A process's state changes a few times a run: decided at once (only expire() reads it).
void CommandPath::service_state(const std::string& role, const std::vector<std::string>& robots, bool running) {
  std::lock_guard<std::mutex> lock(mutex_);
  gateway_.supervisor_says(role, robots, running);
}

// What the fleet tells the bridge (DDS threads): queued for the command thread, which decides with it.
void CommandPath::set_world(double width, double height, const std::vector<std::string>& robots) {
  inbox_.learn(WorldUpdate{width, height, robots});
}

void CommandPath::set_alert(AlertKnowledge a) { inbox_.learn(std::move(a)); }

void CommandPath::forget_alert(std::uint64_t id) { inbox_.learn(AlertGone{id}); }

void CommandPath::set_behaviours(RobotKnowledge k) { inbox_.learn(std::move(k)); }

void CommandPath::on_candidates(const std::string& robot, Tick tick, std::vector<Candidate> candidates) {
  inbox_.learn(CandidateBatch{robot, tick, std::move(candidates), clock_.now().time});
}

void CommandPath::start_progress(dds::Participant& participant) {
  auto progress = std::make_unique<lockstep::node::RegistryProgressWriter>(participant);
  std::lock_guard<std::mutex> lock(mutex_);  // the candidates callback (a DDS thread) may be running already
  registry_.start_progress(std::move(progress));
}

void CommandPath::expire(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  execute(gateway_.expire(now), clock_.now());
}

CommandPath::Snapshot CommandPath::periodic(const PeriodicWork& work) {
  std::lock_guard<std::mutex> lock(mutex_);
  Snapshot s;
  s.clock = clock_.now();
  s.controlled_robot = gateway_.controlled_robot();
  if (!registry_.lockstep() && gateway_.counter().version() != published_counts_version_ && work.interactions) {
    published_counts_version_ = gateway_.counter().version();
    s.counts = gateway_.counter().snapshot();
  }
  s.scene = work.scene && console_.has_subscribers(kChVizScene);
  if (s.scene) s.victims = registry_.viz();
  return s;
}

void CommandPath::publish_counts(const std::vector<InteractionCounter::Snapshot>& counts, SimTime t) {
  for (const auto& snap : counts) {
    const auto m = to_msg(snap, t);
    interaction_writer_.write(m);
    console_.forward<msg::InteractionCounts_PubSubType>(kChInteractions, m, false, snap.operator_id);
  }
}

// Carries out the gateway's actions in order.
void CommandPath::execute(const GatewayActions& actions, SimClock::Now clock) {
  if (!actions.empty()) journal_changes();
  for (const auto& action : actions)
    std::visit(Overloaded{[&](const ForwardAction& f) { forward(f); },
                          [&](const PublishVictimAction& v) { registry_.publish_victim(v.victim_id, knowledge_); },
                          [&](const PublishRegistryProgressAction&) { registry_.publish_progress(true); },
                          [&](const ReplyAction& r) { send_reply(r, clock); }},
               action);
}

void CommandPath::forward(const ForwardAction& f) {
  std::visit(Overloaded{[&](const JoystickCommand& c) { fwd_joystick_->write(to_msg(c)); },
                        [&](const WaypointCommand& c) { fwd_waypoints_->write(to_msg(c)); },
                        [&](const BehaviourCommand& c) { fwd_behaviour_->write(to_msg(c)); },
                        [&](const ModeCommand& c) { fwd_mode_->write(to_msg(c)); },
                        [&](const EstopCommand& c) { fwd_estop_->write(to_msg(c)); },
                        [&](const AlertCommand& c) { fwd_alert_->write(to_msg(c)); },
                        [](const SelectCommand&) {},  // decided by the gateway, never forwarded
                        [](const LabelCommand&) {}},
             f.command);
}

void CommandPath::journal_changes() {
  if (!journal_) return;
  try {
    journal_->record(gateway_, registry_.registry());
  } catch (const std::exception& e) {
    log::error("hmi") << "not journaled (it will not survive a restart): " << e.what();
  }
}

// The single place a reply leaves the bridge.
void CommandPath::send_reply(const ReplyAction& a, SimClock::Now clock) {
  const Reply& r = a.reply;
  if (!r.accepted)
    log::info("hmi") << "rejected " << r.command_kind << " '" << r.command_id << "' from " << r.operator_id << ": "
                     << r.reason;
  // Lockstep: the counts at once, stamped with the decision tick (the trials score each row with
  // the counts as of its tick; a periodic sample stamped with this bridge's clock could carry a
  // later decision's counts under an earlier time).
  if (a.publish_counts) publish_counts(a.counts, registry_.decision_time(clock.time));
  const auto m = to_msg(r, clock.time);
  if (!reply_writer_.write(m))
    log::warn("hmi") << "could not publish the reply to " << r.command_kind << " '" << r.command_id << "' from "
                     << r.operator_id;
  console_.forward<msg::CommandReply_PubSubType>(kChReplies, m, false);
  if (a.ws_client != 0 && !r.accepted)
    console_.send_status(a.ws_client, foxglove::StatusLevel::kWarning,
                         r.command_kind + " '" + r.command_id + "' rejected: " + r.reason);
}

}  // namespace usar::bridge
