// The intervention service with the real simulation over DDS: a robot driven
// into a corner raises a stuck alert, a killed controller goes offline within
// the liveliness lease, profiles change what is raised, late joiners receive
// every open alert, operator commands are answered, and after kill -9 the
// service restores its open alerts from the journal (even a damaged one).
// Ground truth (the sim's wedged flag) is read here only to time the alert.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "common/dds/convert.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::string kCornerWorld = testing::source_dir() + "/intervention/tests/data/corner_world.yaml";

/// A temporary folder with a profile written for one test.
class Scratch {
 public:
  /// Writes `name`.yaml extending the real default profile; returns its path.
  std::string profile(const std::string& name, const std::string& body) const {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "extends: " << testing::source_dir() << "/config/default.yaml\n"
                     << "hmi: {foxglove: {enabled: false}, http: {enabled: false}}\n"
                     << body;
    return p.string();
  }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

 private:
  testing::TempDir dir_{"usar_intervention_it"};
};

/// Every alert (newest state of each id) and attention state seen on the bus, and the sim's clock.
struct Observer {
  dds::Participant participant;
  Latest<msg::Alert_PubSubType> alerts;
  Latest<msg::AttentionState_PubSubType> attention;
  Latest<msg::SimClock_PubSubType> clock;

  Observer(const Profile& p, const std::string& name)
      : participant(p.dds, p.qos, p.time_scale(), name),
        alerts(participant, dds::topic::kAlerts, [](const msg::Alert_& a) { return std::to_string(a.alert_id()); }),
        attention(participant, dds::topic::kAttention, [](const msg::AttentionState_& s) { return s.robot_id(); }),
        clock(participant, dds::topic::kClock, [](const msg::SimClock_&) { return std::string("clock"); }) {}

  std::vector<msg::Alert_> find(const std::string& recogniser, const std::string& robot = "",
                                std::optional<msg::AlertState_> state = std::nullopt) const {
    std::vector<msg::Alert_> out;
    for (const auto& [id, a] : alerts.all())
      if (a.recogniser() == recogniser && (robot.empty() || a.robot_id() == robot) &&
          (!state || a.state() == *state))
        out.push_back(a);
    return out;
  }
  bool open(const std::string& recogniser, const std::string& robot) const {
    for (const auto& a : find(recogniser, robot))
      if (a.state() != msg::ALERT_RESOLVED) return true;
    return false;
  }
};

/// Drives one robot (no controller) by answering each of its frames with a fixed command.
class Driver {
 public:
  Driver(dds::Participant& p, const std::string& robot, double linear) : linear_(linear), writer_(p, dds::topic::kCmdVel) {
    dds::Reader<msg::SensorFrame_PubSubType>::Options o;
    o.keys = {robot};
    o.on_sample = [this](const msg::SensorFrame_& f, const auto&) {
      msg::VelocityCommand_ c;
      c.robot_id(f.robot_id());
      c.tick(f.tick());
      c.stamp(f.stamp());
      c.linear(linear_.load());
      writer_.write(c);
    };
    reader_ = std::make_unique<dds::Reader<msg::SensorFrame_PubSubType>>(p, dds::topic::kSensors, o);
  }
  void set(double linear) { linear_.store(linear); }

 private:
  std::atomic<double> linear_;
  dds::Writer<msg::VelocityCommand_PubSubType> writer_;
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> reader_;
};

/// The first sim time at which the truth says `robot` is wedged.
class WedgeWatch {
 public:
  WedgeWatch(dds::Participant& p, const std::string& robot, double tick_s) {
    dds::Reader<msg::GroundTruthRobot_PubSubType>::Options o;
    o.on_sample = [this, robot, tick_s](const msg::GroundTruthRobot_& t, const auto&) {
      if (t.robot_id() != robot || !t.wedged()) return;
      std::lock_guard<std::mutex> l(m_);
      if (!first_) first_ = SimTime::from_seconds(static_cast<double>(t.tick()) * tick_s);
    };
    reader_ = std::make_unique<dds::Reader<msg::GroundTruthRobot_PubSubType>>(p, dds::topic::kTruthRobots, o);
  }
  std::optional<SimTime> first() const {
    std::lock_guard<std::mutex> l(m_);
    return first_;
  }

 private:
  mutable std::mutex m_;
  std::optional<SimTime> first_;
  std::unique_ptr<dds::Reader<msg::GroundTruthRobot_PubSubType>> reader_;
};

std::string logs(std::initializer_list<Process*> ps) {
  std::string out;
  for (Process* p : ps) out += "\n--- " + p->log_path() + " ---\n" + p->output();
  return out;
}

/// Sends alert commands and collects the replies.
class Operator {
 public:
  explicit Operator(dds::Participant& p)
      : writer_(p, dds::topic::kInterventionCommands), replies_(p, dds::topic::kInterventionReplies) {}
  /// Sends and waits for the reply.
  msg::CommandReply_ send(const std::string& id, std::uint64_t alert, msg::AlertAction_ action) {
    msg::AlertCommand_ c;
    c.command_id(id);
    c.operator_id("alice");
    c.alert_id(alert);
    c.action(action);
    EXPECT_TRUE(wait_until([&] { return writer_.matched() > 0; }, kEventDeadline));
    writer_.write(c);
    const auto r = replies_.wait_for([&](const msg::CommandReply_& x) { return x.command_id() == id; });
    EXPECT_TRUE(r) << "no reply to " << id;
    return r.value_or(msg::CommandReply_{});
  }
  std::size_t replies(const std::string& id) const {
    return replies_.count([&](const msg::CommandReply_& r) { return r.command_id() == id; });
  }
  /// The sim time through which the service has handled its inputs: the stamp of its reply to
  /// a command it refuses without changing anything (acknowledging an alert that never existed).
  /// It handles every input in arrival order on one thread, and what it writes before the reply
  /// (alerts, attention) is on its way to this participant ahead of it.
  SimTime processed() {
    EXPECT_TRUE(wait_until([&] { return writer_.matched() > 0; }, kEventDeadline));
    msg::AlertCommand_ c;
    c.operator_id("probe");
    c.alert_id(kNoAlert);
    c.action(msg::ALERT_ACKNOWLEDGE);
    const auto r = testing::request(replies_, [&](const std::string& id) {
      c.command_id(id);
      writer_.write(c);
    });
    EXPECT_TRUE(r) << "no reply to a probe";
    EXPECT_EQ(r.value_or(msg::CommandReply_{}).status(), msg::REPLY_REJECTED);
    return r ? dds::from_msg(r->stamp()) : SimTime{};
  }

 private:
  static constexpr std::uint64_t kNoAlert = 1'000'000'000;
  dds::Writer<msg::AlertCommand_PubSubType> writer_;
  All<msg::CommandReply_PubSubType> replies_;
};

/// Waits until the service has handled its inputs through sim time `t`: the sim's clock there
/// first (so probing starts when it can succeed), then a probe's reply stamped there.
bool processed_through(const Observer& obs, Operator& op, SimTime t) {
  return wait_until([&] { return obs.clock.has("clock") && dds::from_msg(obs.clock.get("clock").stamp()) >= t; },
                    kEventDeadline) &&
         wait_until([&] { return op.processed() >= t; }, kEventDeadline);
}

// Runs the corner world with `profile_path`: drives robot_1 into the corner and
// returns (wedge start, alerts seen) once `done` holds or 30 s pass.
struct CornerRun {
  std::optional<SimTime> wedged;
  std::vector<msg::Alert_> stuck, patient;
  std::string log;
};

CornerRun run_corner(const std::string& tag, const std::string& profile_path,
                     const std::function<bool(const Observer&)>& done) {
  const Profile p = load_profile(profile_path);
  Observer obs(p, tag + "_observer");
  Driver driver(obs.participant, "robot_1", 0.3);
  WedgeWatch wedge(obs.participant, "robot_1", p.sim.clock.tick_s);
  Process iv(tag + "_intervention", "usar_intervention", {"--profile", profile_path});
  Process sim(tag + "_sim", "usar_sim", {"--profile", profile_path});
  CornerRun r;
  const bool finished = wait_until([&] { return done(obs); }, kEventDeadline);
  r.wedged = wedge.first();
  r.stuck = obs.find("stuck", "robot_1");
  r.patient = obs.find("stuck_patient", "robot_1");
  r.log = logs({&iv, &sim});
  EXPECT_TRUE(finished) << r.log;
  EXPECT_EQ(sim.stop(), 0) << r.log;
  EXPECT_EQ(iv.stop(), 0) << r.log;
  return r;
}

TEST(Intervention, ARobotDrivenIntoACornerRaisesStuckWithin2sAndASecondStuckRecogniserRaisesItsOwn) {
  Scratch s;
  const std::string profile = s.profile("corner", "world: {source: file, file: " + kCornerWorld + "}\n" +
                                                      "sim: {clock: {speed: 2.0}}\n"
                                                      "intervention:\n"
                                                      "  journal_path: " + s.path("alerts.journal") + "\n" +
                                                      "  recognisers:\n"
                                                      "    stuck_patient: {type: stuck, raise_after_cycles: 15}\n");
  const CornerRun r = run_corner("corner_two", profile, [](const Observer& o) {
    return !o.find("stuck", "robot_1").empty() && !o.find("stuck_patient", "robot_1").empty();
  });
  ASSERT_TRUE(r.wedged) << "the robot never wedged" << r.log;
  ASSERT_EQ(r.stuck.size(), 1u) << r.log;
  ASSERT_EQ(r.patient.size(), 1u) << r.log;
  const double latency = (dds::from_msg(r.stuck[0].raised_at()) - *r.wedged).seconds();
  std::cout << "[ measured ] stuck raised " << latency << " s of sim time after the sim found robot_1 wedged\n";
  EXPECT_LE(latency, 2.0) << r.log;
  EXPECT_GE(latency, -0.5) << "raised long before the robot stopped?" << r.log;
  EXPECT_EQ(r.stuck[0].kind(), "stuck");
  EXPECT_EQ(r.stuck[0].state(), msg::ALERT_RAISED);
  EXPECT_NE(r.stuck[0].message().find("robot_1 is stuck"), std::string::npos) << r.stuck[0].message();
  EXPECT_FALSE(r.stuck[0].evidence().empty());
  EXPECT_EQ(r.patient[0].kind(), "stuck");
  EXPECT_GE(r.patient[0].raised_tick(), r.stuck[0].raised_tick() + 12) << "15 cycles instead of 3";
  EXPECT_NE(r.patient[0].alert_id(), r.stuck[0].alert_id());
}

TEST(Intervention, AProfileThatDisablesARecogniserChangesWhatTheRunningSystemRaises) {
  Scratch s;
  const std::string profile = s.profile("corner_disabled", "world: {source: file, file: " + kCornerWorld + "}\n" +
                                                               "sim: {clock: {speed: 2.0}}\n"
                                                               "intervention:\n"
                                                               "  journal_path: " + s.path("alerts.journal") + "\n" +
                                                               "  recognisers:\n"
                                                               "    stuck: {enabled: false}\n"
                                                               "    stuck_patient: {type: stuck, raise_after_cycles: 15}\n");
  const CornerRun r = run_corner("corner_disabled", profile, [](const Observer& o) {
    return !o.find("stuck_patient", "robot_1").empty();
  });
  ASSERT_EQ(r.patient.size(), 1u) << r.log;
  EXPECT_TRUE(r.stuck.empty()) << "'stuck' is disabled: only stuck_patient may raise" << r.log;
  // The log is the interface here: the service's start-up line is its only report of the
  // recognisers it runs (no sample says which are configured).
  EXPECT_NE(r.log.find("6 recogniser(s) active (confused"), std::string::npos) << r.log;
}

TEST(Intervention, KillingAControllerRaisesControllerOfflineWithinTheLeaseForEveryRobotItHosted) {
  Scratch s;
  const std::string profile = s.profile("offline", "world: {source: file, file: " + kCornerWorld + "}\n" +
                                                       "intervention: {journal_path: " + s.path("alerts.journal") +
                                                       "}\n");
  const Profile p = load_profile(profile);
  Observer obs(p, "offline_observer");
  dds::Writer<msg::FleetState_PubSubType> fleet(obs.participant, dds::topic::kFleet);
  Process iv("offline_intervention", "usar_intervention", {"--profile", profile});
  Process sim("offline_sim", "usar_sim", {"--profile", profile});
  auto pair = std::make_unique<Process>("offline_controller_12", "usar_controller",
                                        std::vector<std::string>{"--profile", profile, "--robots", "robot_1,robot_2"});
  Process third("offline_controller_3", "usar_controller", {"--profile", profile, "--robots", "robot_3"});
  Operator op(obs.participant);
  // Running, answered, attention published.
  ASSERT_TRUE(wait_until([&] {
    return obs.attention.has("robot_1") && obs.attention.has("robot_2") && obs.attention.has("robot_3");
  }, kEventDeadline)) << logs({&iv, &sim, pair.get(), &third});
  // With every controller answering, the service has handled 2 s of sim time more (20 cycles,
  // the controllers' allowed tick lag) and raised nothing.
  const SimTime running = op.processed();
  ASSERT_TRUE(processed_through(obs, op, running + SimTime::from_seconds(2.0))) << logs({&iv, &sim});
  ASSERT_TRUE(obs.find("controller_offline").empty()) << logs({&iv, &sim, pair.get(), &third});
  EXPECT_EQ(obs.attention.get("robot_1").level(), msg::ATTENTION_OK);

  // The operator selects robot_3: "operator in control".
  msg::FleetState_ f;
  f.controlled_robot("robot_3");
  ASSERT_TRUE(wait_until([&] {
    fleet.write(f);
    return obs.attention.get("robot_3").level() == msg::ATTENTION_OPERATOR_IN_CONTROL;
  }, kEventDeadline)) << logs({&iv});

  // The requirement is a time: a dead controller is reported within its liveliness lease
  // (qos.state.lease_s, 1 s); 0.3 s more for the delivery.
  pair->signal(SIGKILL);
  const auto killed = Clock::now();
  ASSERT_TRUE(wait_until([&] { return obs.open("controller_offline", "robot_1") && obs.open("controller_offline", "robot_2"); },
                         kEventDeadline))
      << logs({&iv, &sim});
  const double after = std::chrono::duration<double>(Clock::now() - killed).count();
  std::cout << "[ measured ] controller_offline received " << after << " s after SIGKILL (lease "
            << p.qos.state.lease_s << " s)\n";
  EXPECT_LE(after, p.qos.state.lease_s + 0.3) << "within the lease (plus delivery)";
  const auto off = obs.find("controller_offline", "robot_1")[0];
  EXPECT_EQ(off.severity(), msg::SEVERITY_CRITICAL);
  EXPECT_NE(off.message().find("liveliness lapsed"), std::string::npos) << off.message();
  EXPECT_TRUE(wait_until([&] { return obs.attention.get("robot_1").level() == msg::ATTENTION_OFFLINE; }, kEventDeadline));
  EXPECT_EQ(obs.attention.get("robot_2").level(), msg::ATTENTION_OFFLINE);
  EXPECT_FALSE(obs.open("controller_offline", "robot_3")) << "robot_3's controller is a different process";
  EXPECT_EQ(obs.attention.get("robot_3").level(), msg::ATTENTION_OPERATOR_IN_CONTROL);
  // The sim stops the robots whose commands lapsed.
  EXPECT_TRUE(wait_until([&] { return obs.open("safe_stop", "robot_1"); }, kEventDeadline)) << logs({&iv, &sim});

  // A new controller process: the alerts resolve themselves.
  pair = std::make_unique<Process>("offline_controller_12b", "usar_controller",
                                   std::vector<std::string>{"--profile", profile, "--robots", "robot_1,robot_2"});
  EXPECT_TRUE(wait_until([&] {
    return !obs.open("controller_offline", "robot_1") && !obs.open("controller_offline", "robot_2") &&
           !obs.open("safe_stop", "robot_1");
  }, kEventDeadline)) << logs({&iv, &sim, pair.get()});
  EXPECT_EQ(obs.find("controller_offline", "robot_1", msg::ALERT_RESOLVED)[0].resolved_by(), "auto");
  EXPECT_EQ(obs.find("controller_offline", "robot_1").size(), 1u) << "one alert, no duplicates";
  EXPECT_TRUE(wait_until([&] { return obs.attention.get("robot_1").level() == msg::ATTENTION_OK; }, kEventDeadline));
  EXPECT_EQ(pair->stop(), 0);
  EXPECT_EQ(third.stop(), 0);
  EXPECT_EQ(sim.stop(), 0);
  EXPECT_EQ(iv.stop(), 0);
}

TEST(Intervention, LateJoinersGetEveryOpenAlertAndRecentResolvedOnesAndKill9RestoresThemFromTheJournal) {
  Scratch s;
  const std::string journal = s.path("run/alerts.journal");
  // 12 robots without controllers: 12 controller_offline alerts (more than Fast DDS's default 10 instances).
  const std::string profile = s.profile("late", "world: {generator: {robots: 12}}\n"
                                                "intervention:\n"
                                                "  journal_path: " + journal + "\n" +
                                                "  resolved_history: 3\n"
                                                "  recognisers:\n"
                                                "    controller_offline: {params: {startup_grace_s: 1}}\n");
  const Profile p = load_profile(profile);
  Process sim("late_sim", "usar_sim", {"--profile", profile});
  auto iv = std::make_unique<Process>("late_intervention", "usar_intervention", std::vector<std::string>{"--profile", profile});
  std::map<std::uint64_t, msg::Alert_> before;
  std::vector<std::uint64_t> resolved;
  std::string open_robot, dismissed_robot;
  {
    Observer live(p, "late_live_observer");
    Operator op(live.participant);
    ASSERT_TRUE(wait_until([&] { return live.find("controller_offline").size() == 12; }, kEventDeadline))
        << live.find("controller_offline").size() << logs({iv.get(), &sim});
    std::vector<std::uint64_t> ids;
    std::map<std::uint64_t, std::string> robot_of;
    for (const auto& a : live.find("controller_offline")) {
      ids.push_back(a.alert_id());
      robot_of[a.alert_id()] = a.robot_id();
    }
    std::sort(ids.begin(), ids.end());
    open_robot = robot_of[ids[0]];
    dismissed_robot = robot_of[ids[5]];
    op.processed();  // the service's replies reach this participant
    // The operator acknowledges one and resolves five; refusals say why.
    auto r = op.send("ack-1", ids[0], msg::ALERT_ACKNOWLEDGE);
    EXPECT_EQ(r.status(), msg::REPLY_ACCEPTED) << r.reason();
    EXPECT_EQ(r.command_kind(), "alert");
    EXPECT_EQ(r.operator_id(), "alice");
    for (int i = 1; i <= 5; ++i) {
      r = op.send("res-" + std::to_string(i), ids[static_cast<std::size_t>(i)], msg::ALERT_RESOLVE);
      EXPECT_EQ(r.status(), msg::REPLY_ACCEPTED) << r.reason();
      resolved.push_back(ids[static_cast<std::size_t>(i)]);
    }
    r = op.send("res-again", ids[5], msg::ALERT_RESOLVE);
    EXPECT_EQ(r.status(), msg::REPLY_REJECTED);
    EXPECT_NE(r.reason().find("already resolved (by alice"), std::string::npos) << r.reason();
    r = op.send("res-forgotten", ids[1], msg::ALERT_RESOLVE);
    EXPECT_EQ(r.status(), msg::REPLY_REJECTED);
    EXPECT_NE(r.reason().find("forgotten"), std::string::npos) << r.reason();
    r = op.send("unknown", 9999, msg::ALERT_ACKNOWLEDGE);
    EXPECT_EQ(r.status(), msg::REPLY_REJECTED);
    EXPECT_NE(r.reason().find("no alert #9999"), std::string::npos) << r.reason();
    // Once the reply to a later command came (one writer, in order), any second reply to these had come too.
    op.processed();
    EXPECT_EQ(op.replies("res-again"), 1u) << "exactly one reply per command";
    for (const char* id : {"ack-1", "res-1", "res-2", "res-3", "res-4", "res-5", "res-forgotten", "unknown"})
      EXPECT_EQ(op.replies(id), 1u) << "exactly one reply to " << id;

    // A console that starts now: every open alert (7) and the 3 most recently resolved. It has
    // all of them once it has the newest alert and attention samples the live observer saw: one
    // writer each, reliable, in order, so nothing the writers hold for it is still on the way.
    Observer late(p, "late_joiner");
    ASSERT_TRUE(wait_until([&] {
      return late.alerts.newest_sequence() >= live.alerts.newest_sequence() &&
             late.attention.newest_sequence() >= live.attention.newest_sequence();
    }, kEventDeadline)) << late.alerts.all().size() << " alerts, " << late.attention.all().size() << " attention states";
    const auto all = late.alerts.all();
    EXPECT_EQ(all.size(), 10u);
    EXPECT_EQ(late.find("controller_offline", "", msg::ALERT_RAISED).size(), 6u);
    EXPECT_EQ(late.find("controller_offline", "", msg::ALERT_ACKNOWLEDGED).size(), 1u);
    EXPECT_EQ(late.find("controller_offline", "", msg::ALERT_RESOLVED).size(), 3u);
    EXPECT_EQ(all.count(std::to_string(resolved[0])), 0u) << "the oldest resolved alerts left the history";
    EXPECT_EQ(all.count(std::to_string(resolved[1])), 0u);
    EXPECT_EQ(all.count(std::to_string(resolved[4])), 1u);
    EXPECT_EQ(late.attention.all().size(), 12u);
    EXPECT_EQ(late.attention.get(open_robot).level(), msg::ATTENTION_OFFLINE);
    EXPECT_EQ(late.attention.get(dismissed_robot).level(), msg::ATTENTION_OK) << "the operator resolved its alert";
    for (const auto& [id, a] : all) before[a.alert_id()] = a;
  }

  // kill -9 the service; damage the journal's tail the way a crash and a bad disk would.
  iv->signal(SIGKILL);
  EXPECT_EQ(iv->wait(kEventDeadline), 128 + SIGKILL);
  {
    std::ofstream j(journal, std::ios::app | std::ios::binary);
    j << "0badf00d {\"v\":1,\"seq\":99999,\"event\":\"raised\"}\n";
    j << "1234abcd {\"v\":1,\"seq\":100000,\"ev";  // torn: no newline
  }
  iv = std::make_unique<Process>("late_intervention_restarted", "usar_intervention",
                                 std::vector<std::string>{"--profile", profile});
  Observer after(p, "late_after_restart");
  Operator op(after.participant);
  ASSERT_TRUE(wait_until([&] { return after.alerts.all().size() >= 10; }, kEventDeadline))
      << after.alerts.all().size() << logs({iv.get()});
  // Conditions still hold: nothing new may be raised. The restarted service has handled 3 s of
  // sim time from its first input on (startup_grace_s, 1 s, and 20 cycles beyond it) and raised nothing.
  SimTime first;
  ASSERT_TRUE(wait_until([&] { return (first = op.processed()) > SimTime{}; }, kEventDeadline)) << logs({iv.get()});
  ASSERT_TRUE(processed_through(after, op, first + SimTime::from_seconds(3.0))) << logs({iv.get()});
  const auto restored = after.alerts.all();
  EXPECT_EQ(restored.size(), 10u) << logs({iv.get()});
  for (const auto& [id, old] : before) {
    ASSERT_EQ(restored.count(std::to_string(id)), 1u) << "alert #" << id << " lost";
    const auto& a = restored.at(std::to_string(id));
    EXPECT_EQ(a.robot_id(), old.robot_id());
    EXPECT_EQ(a.state(), old.state()) << "#" << id;
    EXPECT_EQ(dds::from_msg(a.raised_at()), dds::from_msg(old.raised_at())) << "original raise time of #" << id;
    EXPECT_EQ(a.raised_tick(), old.raised_tick());
    EXPECT_EQ(a.acknowledged_by(), old.acknowledged_by());
  }
  // The log is the interface: damaged journal lines are reported there (docs/intervention.md).
  const std::string log = iv->output();
  EXPECT_NE(log.find("2 damaged line(s) skipped"), std::string::npos) << log;
  EXPECT_NE(log.find("truncated record"), std::string::npos) << log;
  EXPECT_NE(log.find("checksum mismatch"), std::string::npos) << log;
  EXPECT_TRUE(iv->alive());
  EXPECT_EQ(iv->stop(), 0) << log;
  EXPECT_EQ(sim.stop(), 0);
}

}  // namespace
}  // namespace usar
