// The launcher: starts a profile's services, stops them cleanly, restarts a
// service that dies (its robots safe-stop and resume with the operator's
// settings), and names the culprit when a death ends the run.
#include <gtest/gtest.h>
#include <signal.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/launchPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "common/dds/convert.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/proc_table.h"
#include "tests/support/process.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

using testing::find_process;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

// The launcher's output is its interface (docs/architecture.md, "Processes and the launcher"):
// it is a terminal program, and what it prints (the services' prefixed lines, the culprit's
// name, "all services stopped cleanly") is what its user reads; the exit code says the rest.
bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
std::size_t occurrences(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size())) ++n;
  return n;
}

const std::string kDomain = "dds.domain=" + std::to_string(testing::test_domain());

// --verbose: these tests read every service line and the status block (without it, off a
// terminal, the launcher prints one summary line every 10 s; launcher/tests/tui_test.sh tests that).
std::vector<std::string> args(std::vector<std::string> a) {
  a.push_back("--verbose");
  for (const auto& o : testing::port_overrides()) a.push_back(o);
  return a;
}

TEST(Launcher, RunsTheDefaultProfileForADurationAndStopsCleanly) {
  Process launch("launch_duration", "usar_launch", args({"default", "--duration", "8"}));
  const int rc = launch.wait(60s);
  const std::string out = launch.output();
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(contains(out, "operator console: http://127.0.0.1:" + std::to_string(testing::test_http_port()) + "/"))
      << out;
  for (const char* name : {"sim ", "robot_1 ", "robot_2 ", "robot_3 ", "intervention", "hmi "})
    EXPECT_TRUE(contains(out, name)) << "no output prefixed " << name << "\n" << out;
  EXPECT_TRUE(contains(out, "status      | robot_1")) << "no live status line for robot_1\n" << out;
  EXPECT_TRUE(contains(out, "all services stopped cleanly")) << out;
}

TEST(Launcher, SigtermStopsEveryServiceCleanly) {
  Process launch("launch_sigterm", "usar_launch", args({"default"}));
  ASSERT_TRUE(wait_until([&] { return contains(launch.output(), "status      | robot_3"); }, 30s)) << launch.output();
  launch.signal(SIGTERM);
  EXPECT_EQ(launch.wait(30s), 0) << launch.output();
  EXPECT_TRUE(contains(launch.output(), "all services stopped cleanly")) << launch.output();
  EXPECT_EQ(find_process({"usar_sim", kDomain}), -1) << "the sim outlived the launcher";
}

TEST(Launcher, TheSimDyingEndsTheMissionAndTheLauncherNamesItAndExitsNonZero) {
  Process launch("launch_crash", "usar_launch", args({"default"}));
  pid_t victim = -1;
  ASSERT_TRUE(wait_until([&] { return (victim = find_process({"usar_sim", kDomain})) > 0; }, 30s)) << launch.output();
  // Every service is up: the live status line for robot_2.
  ASSERT_TRUE(wait_until([&] { return contains(launch.output(), "status      | robot_2"); }, 30s)) << launch.output();
  kill(victim, SIGKILL);
  const int rc = launch.wait(30s);
  const std::string out = launch.output();
  EXPECT_EQ(rc, 3) << out;
  EXPECT_TRUE(contains(out, "sim killed by signal 9")) << out;
  EXPECT_TRUE(contains(out, "the mission is over")) << out;
  EXPECT_TRUE(contains(out, "stopping the other services because sim died")) << out;
  EXPECT_FALSE(contains(out, "sim: sim restarting")) << "the sim is never restarted\n" << out;
  EXPECT_EQ(find_process({"usar_controller", "robot_1", kDomain}), -1) << "a controller outlived the launcher";
}

TEST(Launcher, TheBridgePastItsRestartBudgetStopsTheRun) {
  Process launch("launch_bridge", "usar_launch", args({"default", "--set", "launch.restart.max_restarts=0"}));
  pid_t victim = -1;
  ASSERT_TRUE(wait_until([&] { return contains(launch.output(), "status      | robot_2"); }, 30s)) << launch.output();
  ASSERT_TRUE(wait_until([&] { return (victim = find_process({"usar_bridge", kDomain})) > 0; }, 30s)) << launch.output();
  kill(victim, SIGKILL);
  const int rc = launch.wait(30s);
  const std::string out = launch.output();
  EXPECT_EQ(rc, 3) << out;
  EXPECT_TRUE(contains(out, "past its restart budget")) << out;
  EXPECT_TRUE(contains(out, "the run cannot go on without the bridge")) << out;
  EXPECT_TRUE(contains(out, "stopping the other services because hmi died")) << out;
  EXPECT_EQ(find_process({"usar_sim", kDomain}), -1) << "the sim outlived the launcher";
}

namespace msg = usar_msgs::msg::dds_;

// The whole default system under the launcher, watched and commanded over DDS as an operator
// client would (its commands go through the bridge's operator API).
class Supervised : public ::testing::Test {
 protected:
  void start(const std::string& name, std::vector<std::string> extra) {
    // A restart 1 s after the death: the sim's 0.3-s command timeout surely passes first, so the
    // robot's safe stop is an event the tests can wait for.
    std::vector<std::string> a{"default", "--set", "controller.state_dir=" + state_.path().string(), "--set",
                               "launch.restart.initial_backoff_s=1", "--set", "launch.status_period_s=0.5"};
    a.insert(a.end(), extra.begin(), extra.end());
    launch_ = std::make_unique<Process>(name, "usar_launch", args(a));
    profile_ = load_profile("default");
    p_ = std::make_unique<dds::Participant>(profile_.dds, profile_.qos, profile_.time_scale(), "launcher_test");
    status_ = std::make_unique<testing::Latest<msg::RobotStatus_PubSubType>>(
        *p_, dds::topic::kStatus, [](const msg::RobotStatus_& s) { return s.robot_id(); });
    sim_ = std::make_unique<testing::All<msg::SimRobotState_PubSubType>>(*p_, dds::topic::kSimRobotState, 64);
    behaviours_ = std::make_unique<testing::Latest<msg::BehaviourSet_PubSubType>>(
        *p_, dds::topic::kBehaviours, [](const msg::BehaviourSet_& b) { return b.robot_id(); });
    replies_ = std::make_unique<testing::All<msg::CommandReply_PubSubType>>(*p_, dds::topic::kOpReplies);
    services_ = std::make_unique<testing::All<msg::ServiceState_PubSubType>>(*p_, dds::topic::kServiceStates, 64, true);
    mode_ = std::make_unique<dds::Writer<msg::ModeCommand_PubSubType>>(*p_, dds::topic::kOpMode);
    waypoints_ = std::make_unique<dds::Writer<msg::WaypointCommand_PubSubType>>(*p_, dds::topic::kOpWaypoints);
    behaviour_ = std::make_unique<dds::Writer<msg::BehaviourCommand_PubSubType>>(*p_, dds::topic::kOpBehaviour);
    ASSERT_TRUE(wait_until([&] {
      return status_->has("robot_1") && status_->has("robot_2") && status_->has("robot_3") && behaviours_->has("robot_2");
    }, testing::kEventDeadline)) << launch_->output();
    ASSERT_TRUE(wait_until([&] {
      return mode_->matched() > 0 && waypoints_->matched() > 0 && behaviour_->matched() > 0 && replies_->matched() > 0;
    }, testing::kEventDeadline)) << launch_->output();
    // The first command, sent the moment robot_2's status reaches this test, is accepted: the
    // bridge holds a forward until its writer has matched the reader of the controller that
    // publishes robot_2's status (docs/operator-api.md, "After a controller starts"). A no-op, the
    // mode robot_2 is in; sent again only if no reply came (this test's reply reader may match late).
    msg::ModeCommand_ probe;
    probe.action(msg::MODE_ACTION_SET_MODE);
    probe.mode(status_->get("robot_2").mode());
    probe.operator_id("launcher-test");
    probe.robot_id("robot_2");
    const auto r = testing::request(*replies_, [&](const std::string& id) {
      probe.command_id(id);
      mode_->write(probe);
    });
    ASSERT_TRUE(r) << "no reply\n" << launch_->output();
    ASSERT_EQ(r->status(), msg::REPLY_ACCEPTED) << r->reason() << "\n" << launch_->output();
  }

  // Sends a command (fresh ids until the bridge answers: its reply writer may match late) and
  // expects it accepted.
  template <class W, class M>
  void accepted(W& writer, M m) {
    m.operator_id("launcher-test");
    m.robot_id("robot_2");
    const auto r = testing::request(*replies_, [&](const std::string& id) {
      m.command_id(id);
      writer.write(m);
    });
    ASSERT_TRUE(r) << launch_->output();
    ASSERT_EQ(r->status(), msg::REPLY_ACCEPTED) << r->reason();
  }

  // The sim's safe stops of `robot` (a lapse of its velocity commands) among the samples from
  // index `from` on (a start-up lapse, before the fleet runs, is not what the tests look for).
  std::size_t safe_stops(const std::string& robot, std::size_t from = 0) const {
    const auto all = sim_->get();
    std::size_t n = 0;
    for (std::size_t i = from; i < all.size(); ++i)
      if (all[i].robot_id() == robot && all[i].safe_stopped() && all[i].stop_reason().rfind("safe stop", 0) == 0) ++n;
    return n;
  }

  // The safe-stopped samples from index `from` on, one line each (what a failure shows).
  std::string stop_reasons(std::size_t from) const {
    const auto all = sim_->get();
    std::ostringstream out;
    for (std::size_t i = from; i < all.size(); ++i)
      if (all[i].safe_stopped())
        out << all[i].robot_id() << " tick " << all[i].tick() << " (last command tick " << all[i].last_command_tick() << "): " << all[i].stop_reason() << "\n";
    return out.str();
  }

  pid_t pid(const std::string& program, const std::string& robot = {}) const {
    return robot.empty() ? find_process({program, kDomain}) : find_process({program, "--robots " + robot, kDomain});
  }

  void stop_cleanly() {
    launch_->signal(SIGTERM);
    EXPECT_EQ(launch_->wait(30s), 0) << launch_->output();
    EXPECT_TRUE(contains(launch_->output(), "all services stopped cleanly")) << launch_->output();
  }

  testing::TempDir state_{"usar_launch_state"};
  std::unique_ptr<Process> launch_;
  Profile profile_;
  std::unique_ptr<dds::Participant> p_;
  std::unique_ptr<testing::Latest<msg::RobotStatus_PubSubType>> status_;
  std::unique_ptr<testing::All<msg::SimRobotState_PubSubType>> sim_;
  std::unique_ptr<testing::Latest<msg::BehaviourSet_PubSubType>> behaviours_;
  std::unique_ptr<testing::All<msg::CommandReply_PubSubType>> replies_;
  std::unique_ptr<testing::All<msg::ServiceState_PubSubType>> services_;
  std::unique_ptr<dds::Writer<msg::ModeCommand_PubSubType>> mode_;
  std::unique_ptr<dds::Writer<msg::WaypointCommand_PubSubType>> waypoints_;
  std::unique_ptr<dds::Writer<msg::BehaviourCommand_PubSubType>> behaviour_;
};

double schema_gain(const msg::BehaviourSet_& set, const std::string& behaviour, const std::string& schema) {
  for (const auto& b : set.behaviours())
    if (b.name() == behaviour)
      for (const auto& s : b.schemas())
        if (s.name() == schema) return s.gain();
  return -1.0;
}

TEST_F(Supervised, AKilledControllerIsRestartedItsRobotSafeStopsAndResumesWithTheOperatorsSettings) {
  start("launch_restart", {});
  // The operator's settings on robot_2: weighted 0.35, override on, three far-apart waypoints with
  // gain 3 (it reaches at most the first before the end of the test), an edited schema gain.
  msg::ModeCommand_ m;
  m.action(msg::MODE_ACTION_SET_MODE);
  m.mode(msg::MODE_WEIGHTED);
  accepted(*mode_, m);
  m.action(msg::MODE_ACTION_SET_WEIGHT);
  m.autonomy_weight(0.35);
  accepted(*mode_, m);
  m.action(msg::MODE_ACTION_SET_OVERRIDE);
  m.override_on(true);
  accepted(*mode_, m);
  msg::WaypointCommand_ w;
  w.action(msg::WAYPOINT_SET_GAIN);
  w.gain(3.0);
  accepted(*waypoints_, w);
  w.action(msg::WAYPOINT_ADD);
  const std::vector<std::pair<double, double>> sent{{2.0, 2.0}, {18.0, 18.0}, {2.0, 18.0}};
  for (const auto& [x, y] : sent) {
    msg::Point2D_ pt;
    pt.x(x);
    pt.y(y);
    w.points().push_back(pt);
  }
  accepted(*waypoints_, w);
  msg::BehaviourCommand_ b;
  b.action(msg::BEHAVIOUR_SET_PARAM);
  b.behaviour("explore");
  b.schema("avoid_static_obstacles");
  b.param("gain");
  b.value(2.75);
  accepted(*behaviour_, b);
  ASSERT_TRUE(wait_until([&] { return schema_gain(behaviours_->get("robot_2"), "explore", "avoid_static_obstacles") == 2.75; },
                         testing::kEventDeadline));
  ASSERT_TRUE(wait_until([&] { return status_->get("robot_2").waypoints().size() >= 2; }, testing::kEventDeadline));

  const pid_t sim = pid("usar_sim"), r1 = pid("usar_controller", "robot_1"), r3 = pid("usar_controller", "robot_3"),
              intervention = pid("usar_intervention"), bridge = pid("usar_bridge"),
              victim = pid("usar_controller", "robot_2");
  ASSERT_GT(victim, 0);
  const std::size_t from = sim_->size();  // the fleet runs: from here on no robot but robot_2 may stop
  const std::size_t behaviour_sets = behaviours_->count("robot_2");
  kill(victim, SIGKILL);

  // Its robot safe-stops (the sim's command timeout), the launcher says so and restarts it.
  ASSERT_TRUE(wait_until([&] { return safe_stops("robot_2", from) > 0; }, testing::kEventDeadline)) << launch_->output();
  ASSERT_TRUE(wait_until([&] {
    return contains(launch_->output(), "robot_2: controller restarting (1st time, last exit: signal 9)");
  }, testing::kEventDeadline)) << launch_->output();
  pid_t back = -1;
  ASSERT_TRUE(wait_until([&] { return (back = pid("usar_controller", "robot_2")) > 0 && back != victim; },
                         testing::kEventDeadline)) << launch_->output();
  // The launcher told every DDS reader (the bridge forwards it to the console) with the same words.
  const auto restarting = services_->wait_for([](const msg::ServiceState_& s) {
    return s.service() == "robot_2" && s.state() == msg::SERVICE_RESTARTING;
  });
  ASSERT_TRUE(restarting) << launch_->output();
  EXPECT_EQ(restarting->text(), "controller restarting (1st time, last exit: signal 9)");
  EXPECT_EQ(restarting->robots(), std::vector<std::string>{"robot_2"});
  EXPECT_EQ(restarting->last_exit(), "signal 9");
  EXPECT_TRUE(services_->wait_for([](const msg::ServiceState_& s) {
    return s.service() == "robot_2" && s.state() == msg::SERVICE_RUNNING && s.restarts() == 1;
  })) << launch_->output();

  // Every status sample from now on is the new controller's (the old one is dead): it resumes with
  // the operator's mode, weight, override, waypoint gain and queue, and behaviour set.
  const std::size_t before = status_->count("robot_2");
  ASSERT_TRUE(wait_until([&] { return status_->count("robot_2") > before + 2; }, testing::kEventDeadline))
      << launch_->output();
  const msg::RobotStatus_ s = status_->get("robot_2");
  EXPECT_EQ(s.mode(), msg::MODE_WEIGHTED);
  EXPECT_DOUBLE_EQ(s.autonomy_weight(), 0.35);
  EXPECT_TRUE(s.override_active());
  EXPECT_DOUBLE_EQ(s.waypoint_gain(), 3.0);
  ASSERT_GE(s.waypoints().size(), 2u) << "the waypoint queue was not restored";
  ASSERT_LE(s.waypoints().size(), sent.size());
  const std::size_t skip = sent.size() - s.waypoints().size();  // reached before the restart
  for (std::size_t i = 0; i < s.waypoints().size(); ++i) {
    EXPECT_DOUBLE_EQ(s.waypoints()[i].x(), sent[skip + i].first) << i;
    EXPECT_DOUBLE_EQ(s.waypoints()[i].y(), sent[skip + i].second) << i;
  }
  ASSERT_TRUE(wait_until([&] { return schema_gain(behaviours_->get("robot_2"), "explore", "avoid_static_obstacles") == 2.75 &&
                                      behaviours_->count("robot_2") > behaviour_sets; },
                         testing::kEventDeadline));
  // The sim hears from it again: the safe stop ends.
  const std::size_t stops = sim_->size();
  ASSERT_TRUE(wait_until([&] {
    const auto all = sim_->get();
    for (std::size_t i = stops; i < all.size(); ++i)
      if (all[i].robot_id() == "robot_2" && !all[i].safe_stopped()) return true;
    return false;
  }, testing::kEventDeadline)) << "robot_2 did not resume";

  // Nothing else stopped or restarted.
  EXPECT_EQ(pid("usar_sim"), sim);
  EXPECT_EQ(pid("usar_controller", "robot_1"), r1);
  EXPECT_EQ(pid("usar_controller", "robot_3"), r3);
  EXPECT_EQ(pid("usar_intervention"), intervention);
  EXPECT_EQ(pid("usar_bridge"), bridge);
  EXPECT_EQ(safe_stops("robot_1", from), 0u);
  EXPECT_EQ(safe_stops("robot_3", from), 0u);
  EXPECT_TRUE(contains(launch_->output(), "restored the operator's state")) << launch_->output();
  stop_cleanly();
}

// Command ids as idempotency keys across a bridge crash (docs/operator-api.md, "Command ids"): an
// operator client re-sends an accepted command under its id after the bridge was killed (as if
// the reply had been lost with it); the restarted bridge answers with the verdict replayed, and
// robot_2's waypoint queue holds the waypoint once.
TEST_F(Supervised, AReSentCommandAfterABridgeCrashGetsItsVerdictReplayedAndTheRobotGotItOnce) {
  start("launch_idem", {});
  testing::All<msg::WaypointCommand_PubSubType> forwarded(*p_, dds::topic::kRobotWaypoints, 64);
  // The spy's reader having matched the bridge's writer does not mean that writer has matched the
  // spy: each side matches on its own discovery message, and a volatile forward written in
  // between reaches robot_2 but not the spy (it once counted 0 forwards of "idem-far"). The event
  // that proves the writer's side: a forward the spy received. A no-op, robot_2's own waypoint
  // gain, sent under fresh ids until one reaches the spy.
  msg::WaypointCommand_ probe;
  probe.operator_id("launcher-test");
  probe.robot_id("robot_2");
  probe.action(msg::WAYPOINT_SET_GAIN);
  probe.gain(status_->get("robot_2").waypoint_gain());
  const auto is_probe = [](const msg::WaypointCommand_& w) { return w.command_id().rfind("idem-probe-", 0) == 0; };
  bool spy_hears = false;
  const auto probing_ends = std::chrono::steady_clock::now() + testing::kEventDeadline;
  for (int n = 1; !spy_hears && std::chrono::steady_clock::now() < probing_ends; ++n) {
    probe.command_id("idem-probe-" + std::to_string(n));
    waypoints_->write(probe);
    spy_hears = forwarded.wait_for(is_probe, 1s).has_value();
  }
  ASSERT_TRUE(spy_hears) << "no forward of the bridge reached this test's reader\n" << launch_->output();
  const auto waypoint = [](const std::string& id, double x, double y) {
    msg::WaypointCommand_ w;
    w.command_id(id);
    w.operator_id("launcher-test");
    w.robot_id("robot_2");
    w.action(msg::WAYPOINT_ADD);
    msg::Point2D_ pt;
    pt.x(x);
    pt.y(y);
    w.points().push_back(pt);
    return w;
  };
  // Sent until answered, under the same id (a re-send is safe: it is never applied twice).
  const auto answer = [&](const msg::WaypointCommand_& w, bool replay) {
    const auto end = std::chrono::steady_clock::now() + testing::kEventDeadline;
    do {
      waypoints_->write(w);
      if (auto r = replies_->wait_for([&](const msg::CommandReply_& x) {
            return x.command_id() == w.command_id() && (x.reason().rfind("replay: ", 0) == 0) == replay;
          }, 1s))
        return r;
    } while (std::chrono::steady_clock::now() < end);
    return std::optional<msg::CommandReply_>{};
  };
  const msg::WaypointCommand_ far = waypoint("idem-far", 18.0, 18.0);
  const auto first = answer(far, false);
  ASSERT_TRUE(first) << launch_->output();
  ASSERT_EQ(first->status(), msg::REPLY_ACCEPTED) << first->reason();
  ASSERT_TRUE(wait_until([&] { return status_->get("robot_2").waypoints().size() == 1; }, testing::kEventDeadline));

  const pid_t bridge = pid("usar_bridge");
  ASSERT_GT(bridge, 0);
  kill(bridge, SIGKILL);
  pid_t back = -1;
  ASSERT_TRUE(wait_until([&] { return (back = pid("usar_bridge")) > 0 && back != bridge; }, testing::kEventDeadline))
      << launch_->output();

  const auto again = answer(far, true);
  ASSERT_TRUE(again) << "no replayed verdict from the restarted bridge\n" << launch_->output();
  EXPECT_EQ(again->status(), msg::REPLY_ACCEPTED) << again->reason();
  EXPECT_EQ(again->reason(), "replay: accepted before; not applied again");
  EXPECT_EQ(again->command_kind(), "waypoint");
  EXPECT_EQ(again->robot_id(), "robot_2");
  // Control: a new id is a new command; once robot_2 has it, its queue shows what it got.
  const auto next = answer(waypoint("idem-next", 2.0, 18.0), false);
  ASSERT_TRUE(next) << launch_->output();
  ASSERT_EQ(next->status(), msg::REPLY_ACCEPTED) << next->reason();
  ASSERT_TRUE(wait_until([&] {
    const auto w = status_->get("robot_2").waypoints();
    return !w.empty() && w.back().x() == 2.0 && w.back().y() == 18.0;
  }, testing::kEventDeadline)) << launch_->output();
  const auto queue = status_->get("robot_2").waypoints();
  EXPECT_EQ(std::count_if(queue.begin(), queue.end(), [](const auto& w) { return w.x() == 18.0 && w.y() == 18.0; }), 1)
      << "robot_2 got the re-sent waypoint " << queue.size() - 1 << " times";
  EXPECT_EQ(forwarded.count([](const msg::WaypointCommand_& w) { return w.command_id() == "idem-far"; }), 1u);
  stop_cleanly();
}

// Fault injection (issue 21, item 5) is usar_faults (launcher/faults/), its short versions
// launcher_faults_realtime_test and launcher_faults_lockstep_test.

TEST_F(Supervised, AControllerPastItsBudgetStaysDownAndTheRestRunsOn) {
  start("launch_budget", {"--set", "launch.restart.max_restarts=1"});
  const pid_t first = pid("usar_controller", "robot_2"), r1 = pid("usar_controller", "robot_1"),
              sim = pid("usar_sim"), bridge = pid("usar_bridge");
  ASSERT_GT(first, 0);
  const std::size_t from = sim_->size();
  kill(first, SIGKILL);
  pid_t second = -1;
  ASSERT_TRUE(wait_until([&] { return (second = pid("usar_controller", "robot_2")) > 0 && second != first; },
                         testing::kEventDeadline)) << launch_->output();
  kill(second, SIGKILL);
  ASSERT_TRUE(wait_until([&] {
    return contains(launch_->output(), "robot_2: controller down (restart budget spent, last exit: signal 9)");
  }, testing::kEventDeadline)) << launch_->output();
  EXPECT_TRUE(contains(launch_->output(), "it stays down, the other services keep running")) << launch_->output();
  // The status monitor shows it, and the others run on: robot_1 publishes after that.
  ASSERT_TRUE(wait_until([&] {
    return contains(launch_->output(), "status      | robot_2: controller down (restart budget spent");
  }, testing::kEventDeadline)) << launch_->output();
  const std::size_t r1_before = status_->count("robot_1");
  ASSERT_TRUE(wait_until([&] { return status_->count("robot_1") > r1_before + 5; }, testing::kEventDeadline));
  EXPECT_EQ(pid("usar_controller", "robot_2"), -1) << "restarted past its budget";
  EXPECT_EQ(pid("usar_controller", "robot_1"), r1);
  EXPECT_EQ(pid("usar_sim"), sim);
  EXPECT_EQ(pid("usar_bridge"), bridge);
  EXPECT_EQ(safe_stops("robot_1", from), 0u);
  stop_cleanly();
}

TEST_F(Supervised, AKilledInterventionServiceIsRestarted) {
  start("launch_intervention", {});
  const pid_t first = pid("usar_intervention"), sim = pid("usar_sim");
  ASSERT_GT(first, 0);
  const std::size_t from = sim_->size();
  kill(first, SIGKILL);
  ASSERT_TRUE(wait_until([&] {
    return contains(launch_->output(), "intervention: intervention restarting (1st time, last exit: signal 9)");
  }, testing::kEventDeadline)) << launch_->output();
  pid_t back = -1;
  ASSERT_TRUE(wait_until([&] { return (back = pid("usar_intervention")) > 0 && back != first; },
                         testing::kEventDeadline)) << launch_->output();
  // Up again, not only started: its start-up line a second time (written once its signal handlers
  // are in place; stopped before that, it dies of the SIGTERM and the stop is not clean).
  ASSERT_TRUE(wait_until([&] { return occurrences(launch_->output(), "intervention: 6 recogniser(s) active") >= 2; },
                         testing::kEventDeadline)) << launch_->output();
  EXPECT_EQ(pid("usar_sim"), sim);
  EXPECT_EQ(safe_stops("robot_1", from) + safe_stops("robot_2", from) + safe_stops("robot_3", from), 0u)
      << stop_reasons(from) << launch_->output();
  stop_cleanly();
}

TEST(Launcher, RefusesAnInvalidProfileBeforeStartingAnything) {
  Process launch("launch_invalid", "usar_launch", args({"default", "--set", "world.robots=0"}));
  EXPECT_EQ(launch.wait(30s), 2);
  EXPECT_TRUE(contains(launch.output(), "world.robots: 0 is out of range (allowed: 1 .. 10000)")) << launch.output();
  EXPECT_EQ(find_process({"usar_sim", kDomain}), -1);
}

}  // namespace
}  // namespace usar
