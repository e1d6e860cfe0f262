// Durable mission data (issue 21, items 2 and 3) with real processes: kill -9 of the bridge
// and of the intervention service at random moments loses nothing acknowledged and leaves no
// gap in the journals' sequence numbers; a one-robot world run after a default-world run from
// the same folder starts with no foreign alerts or victims.
#include <gtest/gtest.h>
#include <signal.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "common/dds/convert.h"
#include "common/journal/journal.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;

// The journal's sequence numbers run 1, 2, 3, ... (a compaction continues them): no gap.
::testing::AssertionResult no_gap(const std::string& path) {
  const journal::Replay r = journal::read(path, "a journal");
  if (!r.exists) return ::testing::AssertionFailure() << path << " does not exist";
  for (std::size_t i = 1; i < r.entries.size(); ++i)
    if (r.entries[i].seq != r.entries[i - 1].seq + 1)
      return ::testing::AssertionFailure() << path << ":" << r.entries[i].line << ": seq " << r.entries[i].seq
                                           << " after " << r.entries[i - 1].seq;
  for (const auto& p : r.problems)
    if (p.find("truncated record") == std::string::npos) return ::testing::AssertionFailure() << p;
  return ::testing::AssertionSuccess() << r.entries.size() << " records";
}

std::vector<std::string> bridge_args() {
  std::vector<std::string> a{"--profile", "default"};
  for (const auto& o : testing::port_overrides()) a.push_back(o);
  return a;
}

// A scripted operator labels victims the "robots" report while the bridge is killed (SIGKILL) at
// random moments, 8 times; after each restart every label the bridge acknowledged is in the
// registry it republishes (label and who), the operator's counts are at least the acknowledged
// ones, an acknowledged command id still names its command (another under it is refused, the
// same one gets its verdict replayed), and the journal has no gap.
TEST(Durable, Kill9OfTheBridgeAtRandomMomentsLosesNoAcknowledgedLabel) {
  const Profile p = load_profile("default");
  dds::Participant part(p.dds, p.qos, p.time_scale(), "durable_operator");
  dds::Writer<msg::VictimCandidates_PubSubType> candidates(part, dds::topic::kVictimCandidates);
  dds::Writer<msg::VictimLabelCommand_PubSubType> label(part, dds::topic::kOpLabel);
  All<msg::CommandReply_PubSubType> replies(part, dds::topic::kOpReplies, 10000);
  std::mt19937 rng(2121);
  std::map<std::uint32_t, msg::VictimLabel_> acked;  // victim id -> the label the bridge accepted
  std::set<std::string> sent;                       // command ids sent
  std::uint64_t acked_total = 0;
  std::string acked_id;
  std::uint32_t acked_victim = 0;  // the victim acked_id labelled
  const std::string journal = testing::state_dir() + "/run/bridge.journal";
  constexpr int kKills = 8, kPerRound = 12;
  for (int round = 0; round < kKills; ++round) {
    Process bridge("durable_bridge_" + std::to_string(round), "usar_bridge", bridge_args());
    // A console that joins now: the registry the restarted bridge republishes.
    Latest<msg::VictimRecord_PubSubType> registry(part, dds::topic::kVictimRegistry,
                                                  [](const msg::VictimRecord_& r) { return std::to_string(r.victim_id()); });
    // This bridge hears us and we hear it (a dead one stays matched until its lease ends): a
    // probe from another operator (a label of no victim) is answered.
    ASSERT_TRUE(testing::request(replies, [&](const std::string& id) {
      msg::VictimLabelCommand_ probe;
      probe.command_id(id);
      probe.operator_id("durable_probe");
      probe.victim_id(999999);
      probe.label(msg::LABEL_REAL);
      label.write(probe);
    }, std::chrono::milliseconds(500))) << bridge.output();
    // Everything acknowledged before the kills is there, as acknowledged.
    ASSERT_TRUE(wait_until([&] { return registry.all().size() >= acked.size(); }, kEventDeadline))
        << registry.all().size() << " of " << acked.size() << bridge.output();
    for (const auto& [id, l] : acked) {
      const auto r = registry.get(std::to_string(id));
      EXPECT_EQ(r.label(), l) << "victim " << id << " after kill " << round;
      EXPECT_EQ(r.labelled_by(), "durable_op") << "victim " << id;
    }
    if (!acked_id.empty()) {  // the command-id window survived
      // Another command under the acknowledged id (the other label): refused.
      msg::VictimLabelCommand_ again;
      again.command_id(acked_id);
      again.operator_id("durable_op");
      again.victim_id(acked_victim);
      again.label(acked.at(acked_victim) == msg::LABEL_REAL ? msg::LABEL_NEGATIVE : msg::LABEL_REAL);
      label.write(again);
      const auto dup = replies.wait_for([&](const msg::CommandReply_& r) {
        return r.command_id() == acked_id && r.reason().find("duplicate command id") != std::string::npos;
      });
      EXPECT_TRUE(dup.has_value()) << "an acknowledged id was accepted again after kill " << round;
      // The same command again: its verdict replayed (docs/operator-api.md, "Command ids").
      again.label(acked.at(acked_victim));
      label.write(again);
      const auto replay = replies.wait_for([&](const msg::CommandReply_& r) {
        return r.command_id() == acked_id && r.reason() == "replay: accepted before; not applied again";
      });
      EXPECT_TRUE(replay.has_value() && replay->status() == msg::REPLY_ACCEPTED)
          << "no replayed verdict for " << acked_id << " after kill " << round;
    }
    // This round's victims: robot_1 reports kPerRound objects at new places.
    msg::VictimCandidates_ c;
    c.robot_id("robot_1");
    c.tick(static_cast<std::uint64_t>(round + 1));
    for (int i = 0; i < kPerRound; ++i) {
      msg::VictimCandidate_ v;
      v.position().x(1.0 + 1.5 * i);
      v.position().y(1.0 + 2.0 * round);
      v.range(2.0f);
      v.sightings(1);
      c.candidates().push_back(v);
    }
    const std::size_t before = registry.all().size();
    // Written again until taken in (the same list merges into the same records).
    ASSERT_TRUE(wait_until([&] {
      candidates.write(c);
      return wait_until([&] { return registry.all().size() >= before + kPerRound; }, std::chrono::milliseconds(500));
    }, kEventDeadline)) << bridge.output();
    std::vector<std::uint32_t> fresh;
    for (const auto& [key, r] : registry.all())
      if (r.label() == msg::LABEL_UNKNOWN) fresh.push_back(r.victim_id());
    // Label them as fast as possible and kill the bridge at a random moment meanwhile.
    const int kill_after_ms = std::uniform_int_distribution<int>(0, 60)(rng);
    std::thread killer([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
      bridge.signal(SIGKILL);
    });
    std::vector<std::pair<std::string, std::uint32_t>> ids;
    for (std::uint32_t v : fresh) {
      msg::VictimLabelCommand_ l;
      l.command_id("durable-" + std::to_string(round) + "-" + std::to_string(v));
      l.operator_id("durable_op");
      l.victim_id(v);
      l.label(v % 2 ? msg::LABEL_REAL : msg::LABEL_NEGATIVE);
      label.write(l);
      sent.insert(l.command_id());
      ids.emplace_back(l.command_id(), v);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    killer.join();
    EXPECT_EQ(bridge.wait(kEventDeadline), 128 + SIGKILL);
    for (const auto& [id, v] : ids) {
      const std::string cid = id;
      const auto r = replies.first([&](const msg::CommandReply_& x) { return x.command_id() == cid; });
      if (r && r->status() == msg::REPLY_ACCEPTED) {
        acked[v] = v % 2 ? msg::LABEL_REAL : msg::LABEL_NEGATIVE;
        ++acked_total;
        acked_id = cid;
        acked_victim = v;
      }
    }
    ASSERT_TRUE(no_gap(journal)) << "after kill " << round;
  }
  std::cout << "[ measured ] " << acked_total << " labels acknowledged of " << sent.size() << " sent across " << kKills
            << " kills; every acknowledged one survived\n";
  EXPECT_GT(acked_total, 0u) << "the bridge answered some labels before the kills";
  EXPECT_LT(acked_total, sent.size()) << "some kills landed while labels were in flight";
}

// A scripted operator acknowledges alerts while the intervention service is killed (SIGKILL) at
// random moments, 6 times (12 robots without controllers: 12 controller_offline alerts); after
// each restart every acknowledgement the service confirmed is in the alerts it republishes, and
// its journal has no gap.
TEST(Durable, Kill9OfTheInterventionServiceAtRandomMomentsLosesNoAcknowledgedAlertState) {
  std::vector<std::string> args = bridge_args();
  for (const char* o : {"intervention.recognisers.controller_offline.params.startup_grace_s=1",
                        "world.generator.robots=12"})
    args.insert(args.end(), {"--set", o});
  const Profile p = load_profile("default", {"world.generator.robots=12"});
  Process sim("durable_alert_sim", "usar_sim", args);
  dds::Participant part(p.dds, p.qos, p.time_scale(), "durable_alert_operator");
  dds::Writer<msg::AlertCommand_PubSubType> command(part, dds::topic::kInterventionCommands);
  All<msg::CommandReply_PubSubType> replies(part, dds::topic::kInterventionReplies, 1000);
  std::mt19937 rng(2124);
  std::set<std::uint64_t> acked;
  std::size_t sent = 0;
  const std::string journal = testing::state_dir() + "/run/alerts.journal";
  for (int round = 0; round < 6; ++round) {
    Process iv("durable_alert_iv_" + std::to_string(round), "usar_intervention", args);
    Latest<msg::Alert_PubSubType> alerts(part, dds::topic::kAlerts,
                                         [](const msg::Alert_& a) { return std::to_string(a.alert_id()); });
    ASSERT_TRUE(testing::request(replies, [&](const std::string& id) {
      msg::AlertCommand_ probe;
      probe.command_id(id);
      probe.operator_id("durable_probe");
      probe.alert_id(999999);
      probe.action(msg::ALERT_ACKNOWLEDGE);
      command.write(probe);
    }, std::chrono::milliseconds(500))) << iv.output();
    ASSERT_TRUE(wait_until([&] { return alerts.all().size() >= 12; }, kEventDeadline)) << alerts.all().size() << iv.output();
    for (std::uint64_t id : acked) {
      const auto a = alerts.get(std::to_string(id));
      EXPECT_EQ(a.state(), msg::ALERT_ACKNOWLEDGED) << "alert #" << id << " after kill " << round;
      EXPECT_EQ(a.acknowledged_by(), "durable_op") << "alert #" << id;
    }
    std::vector<std::uint64_t> open;
    for (const auto& [key, a] : alerts.all())
      if (a.state() == msg::ALERT_RAISED) open.push_back(a.alert_id());
    const int kill_after_ms = std::uniform_int_distribution<int>(0, 15)(rng);
    std::thread killer([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
      iv.signal(SIGKILL);
    });
    std::vector<std::pair<std::string, std::uint64_t>> ids;
    for (std::size_t i = 0; i < open.size() && i < 2; ++i) {
      msg::AlertCommand_ c;
      c.command_id("ack-" + std::to_string(round) + "-" + std::to_string(open[i]));
      c.operator_id("durable_op");
      c.alert_id(open[i]);
      c.action(msg::ALERT_ACKNOWLEDGE);
      command.write(c);
      ids.emplace_back(c.command_id(), open[i]);
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    killer.join();
    EXPECT_EQ(iv.wait(kEventDeadline), 128 + SIGKILL);
    for (const auto& [cid, alert] : ids) {
      const std::string id = cid;
      const auto r = replies.first([&](const msg::CommandReply_& x) { return x.command_id() == id; });
      if (r && r->status() == msg::REPLY_ACCEPTED) acked.insert(alert);
    }
    ASSERT_TRUE(no_gap(journal)) << "after kill " << round;
  }
  std::cout << "[ measured ] " << acked.size() << " acknowledgements confirmed of " << sent
            << " sent across 6 kills; every confirmed one survived\n";
  EXPECT_EQ(sim.stop(), 0);
}

// The issue's case: a run on the default world (3 robots) leaves alerts for robot_1..3 and a
// victim robot_3 found; a one-robot world run from the same folder then starts clean (no alert
// or victim of robot_2 or robot_3 is restored or raised), the earlier journals set aside. A
// control: running the one-robot world again continues its own mission (its alert restored).
TEST(Durable, AOneRobotWorldAfterADefaultWorldRunStartsWithNoForeignAlertsOrVictims) {
  auto args = [](int robots) {
    std::vector<std::string> a = bridge_args();
    for (const std::string& o : std::vector<std::string>{"intervention.recognisers.controller_offline.params.startup_grace_s=1",
                                 "world.generator.robots=" + std::to_string(robots)})
      a.insert(a.end(), {"--set", o});
    return a;
  };
  // One run: sim, intervention service and bridge, no controllers (so controller_offline is raised
  // for every robot); `during` runs while they are up, with a fresh console.
  auto run = [&](int robots, const std::function<void(dds::Participant&)>& during) {
    const Profile p = load_profile("default", {"world.generator.robots=" + std::to_string(robots)});
    Process sim("durable_sim_" + std::to_string(robots), "usar_sim", args(robots));
    Process iv("durable_intervention_" + std::to_string(robots), "usar_intervention", args(robots));
    Process bridge("durable_bridge_w" + std::to_string(robots), "usar_bridge", args(robots));
    {
      dds::Participant part(p.dds, p.qos, p.time_scale(), "durable_console");
      during(part);
    }
    EXPECT_EQ(bridge.stop(), 0) << bridge.output();
    EXPECT_EQ(iv.stop(), 0) << iv.output();
    EXPECT_EQ(sim.stop(), 0);
    return iv.output() + bridge.output();
  };
  auto robots_of = [](const All<msg::Alert_PubSubType>& alerts) {
    std::set<std::string> out;
    for (const auto& a : alerts.get()) out.insert(a.robot_id());
    return out;
  };
  std::uint64_t one_robot_alert = 0;
  // 1. The default world: alerts for all three; robot_3 finds a victim.
  run(3, [&](dds::Participant& part) {
    All<msg::Alert_PubSubType> alerts(part, dds::topic::kAlerts, 100, true);
    Latest<msg::VictimRecord_PubSubType> registry(part, dds::topic::kVictimRegistry,
                                                  [](const msg::VictimRecord_& r) { return std::to_string(r.victim_id()); });
    dds::Writer<msg::VictimCandidates_PubSubType> candidates(part, dds::topic::kVictimCandidates);
    msg::VictimCandidates_ c;
    c.robot_id("robot_3");
    c.tick(1);
    msg::VictimCandidate_ v;
    v.position().x(4.0);
    v.position().y(4.0);
    c.candidates().push_back(v);
    ASSERT_TRUE(wait_until([&] {
      candidates.write(c);
      return wait_until([&] { return !registry.all().empty(); }, std::chrono::milliseconds(500));
    }, kEventDeadline));
    ASSERT_TRUE(wait_until([&] { return robots_of(alerts).size() == 3; }, kEventDeadline)) << robots_of(alerts).size();
  });
  // 2. A one-robot world from the same folder: robot_1's alert is raised anew and nothing of the others.
  const std::string log = run(1, [&](dds::Participant& part) {
    All<msg::Alert_PubSubType> alerts(part, dds::topic::kAlerts, 100, true);
    Latest<msg::VictimRecord_PubSubType> registry(part, dds::topic::kVictimRegistry,
                                                  [](const msg::VictimRecord_& r) { return std::to_string(r.victim_id()); });
    All<msg::CommandReply_PubSubType> replies(part, dds::topic::kOpReplies);
    dds::Writer<msg::SelectRobot_PubSubType> select(part, dds::topic::kOpSelect);
    ASSERT_TRUE(wait_until([&] { return robots_of(alerts).count("robot_1") == 1; }, kEventDeadline));
    // The bridge has answered a command, so it has published whatever it restored (it does that
    // before it reads any), and this reader is durable: it has every alert the service holds.
    ASSERT_TRUE(testing::request(replies, [&](const std::string& id) {
      msg::SelectRobot_ s;
      s.command_id(id);
      s.operator_id("durable_op");
      s.robot_id("robot_1");
      select.write(s);
    }, std::chrono::milliseconds(500)));
    EXPECT_EQ(robots_of(alerts), (std::set<std::string>{"robot_1"})) << "foreign alerts restored or raised";
    for (const auto& a : alerts.get()) {
      EXPECT_EQ(a.state(), msg::ALERT_RAISED) << "alert #" << a.alert_id() << " was restored, not raised anew";
      one_robot_alert = a.alert_id();
    }
    EXPECT_TRUE(registry.all().empty()) << "a victim of robot_3 was restored";
  });
  EXPECT_NE(log.find("set aside as"), std::string::npos) << log;
  const std::string run_dir = testing::state_dir() + "/run";
  bool aside = false;
  for (const auto& e : std::filesystem::directory_iterator(run_dir))
    aside = aside || e.path().string().find("alerts.journal.m1-") != std::string::npos;
  EXPECT_TRUE(aside) << "the default world's alert journal is kept aside, not deleted";
  // 3. Control: the one-robot world again continues its mission: its alert comes back as it was.
  run(1, [&](dds::Participant& part) {
    All<msg::Alert_PubSubType> alerts(part, dds::topic::kAlerts, 100, true);
    EXPECT_TRUE(alerts.wait_for([&](const msg::Alert_& a) { return a.alert_id() == one_robot_alert; }))
        << "the same world's mission was not continued";
  });
}

// The launcher decides the mission once: --resume without a mission of this world is refused
// before anything starts; a plain run starts one and the next continues it; --new-mission starts
// another on the same world and the last one's journal is set aside.
TEST(Durable, TheLauncherStartsContinuesOrRenewsTheMission) {
  auto launch = [](const std::vector<std::string>& extra) {
    std::vector<std::string> a{"default", "--duration", "1", "--quiet", "--set", "launch.sim=false", "--set",
                               "launch.controllers=false", "--set", "launch.bridge=false"};
    a.insert(a.end(), extra.begin(), extra.end());
    Process l("durable_launch", "usar_launch", a);
    const int rc = l.wait(kEventDeadline);
    return std::make_pair(rc, l.output());
  };
  const auto resume = launch({"--resume"});
  EXPECT_EQ(resume.first, 1) << resume.second;
  EXPECT_NE(resume.second.find("there is no mission to resume"), std::string::npos) << resume.second;
  EXPECT_EQ(resume.second.find("USAR Teleautonomy"), std::string::npos) << "refused before anything started";
  const auto first = launch({});
  EXPECT_EQ(first.first, 0) << first.second;
  EXPECT_NE(first.second.find("mission m1-"), std::string::npos) << first.second;
  EXPECT_NE(first.second.find("(new)"), std::string::npos) << first.second;
  const auto again = launch({"--resume"});
  EXPECT_EQ(again.first, 0) << again.second;
  EXPECT_NE(again.second.find("(continued)"), std::string::npos) << again.second;
  const auto renewed = launch({"--new-mission"});
  EXPECT_EQ(renewed.first, 0) << renewed.second;
  EXPECT_NE(renewed.second.find("mission m2-"), std::string::npos) << renewed.second;
  EXPECT_NE(renewed.second.find("set aside as"), std::string::npos) << "the m1 journal" << renewed.second;
}

}  // namespace
}  // namespace usar
