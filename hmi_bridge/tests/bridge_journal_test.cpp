// The bridge's journal (victim registry, interaction counts, command ids): what a restart
// restores equals what was acknowledged, damaged tails are skipped, compaction keeps it bounded.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "hmi_bridge/core/bridge_journal.h"
#include "hmi_bridge/core/command_gateway.h"
#include "tests/support/temp_dir.h"

namespace usar::bridge {
namespace {

using Clock = std::chrono::steady_clock;

// The gateway's options for these tests. The per-operator rate limit is OperatorIntake's, in
// front of the gateway (rate_limiter_test), so the gateway alone takes the thousands of commands a
// long mission here sends within milliseconds of wall time.
CommandGateway::Options without_rate_limit() { return CommandGateway::Options{}; }

// One bridge's state and its journal at `path`, restored from what the file holds.
struct Bridge {
  explicit Bridge(const std::string& path, int compact_kib = 4096, std::vector<std::string> robots = {"robot_1", "robot_2"})
      : gateway(without_rate_limit()), registry(0.5) {
    knowledge.robot_seen("robot_1");
    knowledge.robot_seen("robot_2");
    knowledge.set_arena(20, 20);
    const journal::Replay raw = journal::read(path, "the bridge journal");
    replay = decode_bridge_journal(raw, path);
    dropped = drop_foreign_robots(replay.state, robots);
    registry.restore(replay.state.victims);
    gateway.restore(replay.state.command_ids, replay.state.counts);
    for (const auto& [id, r] : registry.records()) knowledge.set_victim({id, r.label});
    journal = std::make_unique<BridgeJournal>(path, false, raw.last_seq + 1, raw.ends_mid_line, "m1-test", compact_kib,
                                              replay.state, gateway.tracker().admitted_total());
  }
  // A command as CommandPath runs it: the gateway decides, the journal records, then replies go out.
  std::vector<Reply> command(const OperatorCommand& c) {
    const GatewayActions a = gateway.handle(c, 0, knowledge, registry, SimTime::from_seconds(3), Clock::now());
    journal->record(gateway, registry);
    std::vector<Reply> out;
    for (const auto& x : a)
      if (const auto* r = std::get_if<ReplyAction>(&x)) out.push_back(r->reply);
    return out;
  }
  // A robot's verdict, as CommandPath runs it.
  std::vector<Reply> verdict(const std::string& id, const std::string& op, bool accepted, const std::string& why = {}) {
    Reply v;
    v.command_id = id;
    v.operator_id = op;
    v.accepted = accepted;
    v.reason = why;
    const GatewayActions a = gateway.verdict(v, Clock::now());
    journal->record(gateway, registry);
    std::vector<Reply> out;
    for (const auto& x : a)
      if (const auto* r = std::get_if<ReplyAction>(&x)) out.push_back(r->reply);
    return out;
  }
  void sight(const std::string& robot, Vec2 where) {
    for (std::uint32_t id : registry.on_candidates(robot, {{where, VictimLabel::kUnknown}}, SimTime::from_seconds(1)))
      knowledge.set_victim({id, registry.find(id)->label});
    journal->record(gateway, registry);
  }
  FleetKnowledge knowledge;
  CommandGateway gateway;
  VictimRegistry registry;
  BridgeReplay replay;
  std::vector<std::string> dropped;
  std::unique_ptr<BridgeJournal> journal;
};

TEST(BridgeJournal, ARestartRestoresLabelsWhoLabelledThemCountsAndTheCommandIdWindow) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  {
    Bridge b(path);
    b.sight("robot_1", Vec2(5, 5));
    b.sight("robot_2", Vec2(9, 2));
    ASSERT_TRUE(b.command(LabelCommand{{"l-1", "alice", "robot_1"}, 1, VictimLabel::kReal})[0].accepted);
    ASSERT_TRUE(b.command(LabelCommand{{"l-2", "bob", "robot_2"}, 2, VictimLabel::kNegative})[0].accepted);
    ASSERT_FALSE(b.command(LabelCommand{{"l-3", "bob", "robot_2"}, 99, VictimLabel::kReal})[0].accepted);
  }  // "killed": only the file survives
  Bridge r(path);
  EXPECT_TRUE(r.replay.problems.empty());
  ASSERT_EQ(r.registry.records().size(), 2u);
  const VictimRecord* v1 = r.registry.find(1);
  ASSERT_NE(v1, nullptr);
  EXPECT_EQ(v1->label, VictimLabel::kReal);
  EXPECT_EQ(v1->labelled_by, "alice");
  EXPECT_EQ(v1->label_source, "operator");
  EXPECT_EQ(v1->first_seen_by, "robot_1");
  EXPECT_EQ(r.registry.find(2)->labelled_by, "bob");
  EXPECT_EQ(r.gateway.counter().count_of("alice", "robot_1", "victim_label"), 1u);
  EXPECT_EQ(r.gateway.counter().snapshot().back().rejected, 1u) << "bob's refused label";
  // The command-id window survives: a repeated id is refused, not executed twice.
  const auto again = r.command(LabelCommand{{"l-1", "alice", "robot_1"}, 1, VictimLabel::kNegative});
  EXPECT_FALSE(again[0].accepted);
  EXPECT_NE(again[0].reason.find("duplicate command id 'l-1'"), std::string::npos) << again[0].reason;
  EXPECT_EQ(r.registry.find(1)->label, VictimLabel::kReal);
  // Revisions survive: sightings 1, 2, alice's label 3, bob's 4; the next change is 5.
  EXPECT_EQ(v1->revision, 3u);
  EXPECT_EQ(r.registry.find(2)->revision, 4u);
  // New victims get new ids and revisions (never reused).
  r.sight("robot_1", Vec2(15, 15));
  ASSERT_NE(r.registry.find(3), nullptr);
  EXPECT_EQ(r.registry.find(3)->revision, 5u);
}

TEST(BridgeJournal, ControlWithoutTheJournalTheSameIdsAreForgotten) {
  usar::testing::TempDir dir("usar_bridge_journal");
  {
    Bridge b((dir / "a.journal").string());
    b.command(SelectCommand{{"s-1", "alice", "robot_1"}});
  }
  Bridge other((dir / "b.journal").string());
  EXPECT_TRUE(other.command(SelectCommand{{"s-1", "alice", "robot_1"}})[0].accepted);
  EXPECT_TRUE(other.registry.records().empty());
}

TEST(BridgeJournal, ATornLastRecordIsSkippedAndEverythingBeforeItRestored) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  {
    Bridge b(path);
    b.sight("robot_1", Vec2(5, 5));
    b.command(LabelCommand{{"l-1", "alice", "robot_1"}, 1, VictimLabel::kReal});
  }
  std::ofstream(path, std::ios::app) << "89abcdef {\"v\":1,\"seq\":9,\"kind\":\"vic";
  Bridge r(path);
  ASSERT_EQ(r.replay.problems.size(), 1u);
  EXPECT_NE(r.replay.problems[0].find("truncated record"), std::string::npos);
  EXPECT_EQ(r.registry.find(1)->label, VictimLabel::kReal);
  r.command(SelectCommand{{"s-1", "alice", "robot_1"}});
  Bridge again(path);
  EXPECT_EQ(again.replay.problems.size(), 1u) << "the torn line stays isolated: " << again.replay.problems.back();
  EXPECT_EQ(again.gateway.tracker().window().back().second, "s-1");
}

TEST(BridgeJournal, VictimsOfRobotsNotInTheWorldAreNotRestored) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  {
    Bridge b(path);
    b.sight("robot_1", Vec2(5, 5));
    b.sight("robot_2", Vec2(9, 2));
  }
  Bridge one(path, 4096, {"robot_1"});
  EXPECT_EQ(one.registry.records().size(), 1u);
  ASSERT_EQ(one.dropped.size(), 1u);
  EXPECT_NE(one.dropped[0].find("robot_2"), std::string::npos);
}

TEST(BridgeJournal, ALongMissionIsCompactedWhileRunningAndStaysBoundedWithNothingLost) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  std::uint64_t max_bytes = 0;
  {
    Bridge b(path, 64);
    b.sight("robot_1", Vec2(5, 5));
    for (int i = 0; i < 30000; ++i) {
      b.command(SelectCommand{{"s-" + std::to_string(i), "alice", i % 2 ? "robot_1" : "robot_2"}});
      max_bytes = std::max(max_bytes, b.journal->bytes());
    }
    b.command(LabelCommand{{"l-1", "alice", "robot_1"}, 1, VictimLabel::kReal});
    EXPECT_GT(b.journal->compactions(), 5u);
  }
  // Bounded by twice what a compaction keeps (the 20000-id window, about 440 KiB) at most.
  EXPECT_LE(max_bytes, 2u * 1024u * 1024u);
  Bridge r(path);
  EXPECT_TRUE(r.replay.problems.empty());
  EXPECT_EQ(r.registry.find(1)->label, VictimLabel::kReal);
  EXPECT_EQ(r.gateway.tracker().window().size(), 20000u) << "the window, whole";
  // s-29999 selected robot_1 (odd ids robot_1): under its id robot_2 is another command, refused;
  // the same select again is its verdict replayed, not applied again.
  EXPECT_FALSE(r.command(SelectCommand{{"s-29999", "alice", "robot_2"}})[0].accepted) << "the newest id is remembered";
  const auto replayed = r.command(SelectCommand{{"s-29999", "alice", "robot_1"}});
  EXPECT_TRUE(replayed[0].accepted && is_replay(replayed[0])) << replayed[0].reason;
  EXPECT_FALSE(r.command(SelectCommand{{"s-10001", "alice", "robot_1"}})[0].accepted) << "the oldest kept id too";
  EXPECT_TRUE(r.command(SelectCommand{{"s-5", "alice", "robot_1"}})[0].accepted) << "beyond the window: forgotten";
  const journal::Replay raw = journal::read(path, "the bridge journal");
  for (std::size_t i = 1; i < raw.entries.size(); ++i) ASSERT_EQ(raw.entries[i].seq, raw.entries[i - 1].seq + 1);
}

// Command ids as idempotency keys across a restart (docs/operator-api.md, "Command ids").
TEST(BridgeJournal, AfterARestartAReSentIdGetsTheVerdictItGotBeforeAndIsNotAppliedAgain) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  const OperatorCommand label = LabelCommand{{"l-1", "alice", "robot_1"}, 1, VictimLabel::kReal};
  const OperatorCommand nobody = LabelCommand{{"l-2", "alice", "robot_1"}, 99, VictimLabel::kReal};
  const OperatorCommand go = WaypointCommand{{"w-1", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(3, 3)}, 0};
  const OperatorCommand blocked = WaypointCommand{{"w-2", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(4, 4)}, 0};
  std::string refusal;
  {
    Bridge b(path);
    b.sight("robot_1", Vec2(5, 5));
    ASSERT_TRUE(b.command(label)[0].accepted);
    const auto r = b.command(nobody);
    ASSERT_FALSE(r[0].accepted);
    refusal = r[0].reason;
    ASSERT_TRUE(b.command(go).empty()) << "forwarded to robot_2";
    ASSERT_TRUE(b.command(blocked).empty());
    ASSERT_TRUE(b.verdict("w-1", "alice", true)[0].accepted);
    ASSERT_FALSE(b.verdict("w-2", "alice", false, "no path")[0].accepted);
  }  // killed
  Bridge r(path);
  const std::uint64_t total = r.gateway.counter().total("alice");
  const std::uint64_t rejected = r.gateway.counter().snapshot().at(0).rejected;
  const std::uint64_t revision = r.registry.find(1)->revision;
  const auto l = r.command(label);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_TRUE(l[0].accepted);
  EXPECT_EQ(l[0].reason, "replay: accepted before; not applied again");
  EXPECT_EQ(r.registry.find(1)->revision, revision) << "not labelled again";
  const auto n = r.command(nobody);
  EXPECT_FALSE(n[0].accepted);
  EXPECT_EQ(n[0].reason, "replay: " + refusal);
  const auto g = r.command(go);
  ASSERT_EQ(g.size(), 1u) << "answered at once, not forwarded";
  EXPECT_TRUE(g[0].accepted);
  EXPECT_TRUE(is_replay(g[0]));
  EXPECT_EQ(g[0].command_kind, "waypoint");
  EXPECT_EQ(g[0].robot_id, "robot_2");
  EXPECT_EQ(r.command(blocked)[0].reason, "replay: no path");
  EXPECT_EQ(r.gateway.pending(), 0u);
  EXPECT_EQ(r.gateway.counter().total("alice"), total) << "replays are not interactions";
  EXPECT_EQ(r.gateway.counter().snapshot().at(0).rejected, rejected);
  // Control: a new id is handled normally.
  EXPECT_TRUE(r.command(WaypointCommand{{"w-3", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(3, 3)}, 0}).empty());
  EXPECT_EQ(r.gateway.pending(), 1u);
}

TEST(BridgeJournal, AnIdAdmittedButNotAnsweredBeforeTheRestartGetsATruthfulAnswerOnce) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  const OperatorCommand go = WaypointCommand{{"w-1", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(3, 3)}, 0};
  {
    Bridge b(path);
    ASSERT_TRUE(b.command(go).empty());
    ASSERT_EQ(b.gateway.pending(), 1u);
  }  // killed before robot_2 answered
  const std::string lost =
      "the bridge restarted before robot_2 answered command id 'w-1'; the command may have been applied "
      "(check before sending it again under a new id)";
  {
    Bridge r(path);
    const auto first = r.command(go);
    ASSERT_EQ(first.size(), 1u);
    EXPECT_FALSE(first[0].accepted);
    EXPECT_EQ(first[0].reason, lost);
    EXPECT_FALSE(is_replay(first[0])) << "the command's first and only verdict";
    EXPECT_EQ(r.gateway.pending(), 0u) << "not forwarded again";
    EXPECT_EQ(r.gateway.counter().snapshot().at(0).rejected, 1u) << "counted once, as its verdict";
    EXPECT_EQ(r.command(go)[0].reason, "replay: " + lost);
    EXPECT_EQ(r.gateway.counter().snapshot().at(0).rejected, 1u);
    // The id still names its command: another under it is refused.
    const auto other = r.command(WaypointCommand{{"w-1", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(9, 9)}, 0});
    EXPECT_NE(other[0].reason.find("duplicate command id 'w-1'"), std::string::npos) << other[0].reason;
  }
  Bridge again(path);
  EXPECT_EQ(again.command(go)[0].reason, "replay: " + lost) << "that verdict is journaled too";
}

TEST(BridgeJournal, EachOperatorsNewestVerdictsSurviveARestartOlderAnsweredIdsAreStillNotAppliedAgain) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  const auto select = [](int i, const std::string& op = "alice") {
    return OperatorCommand{SelectCommand{{"s-" + std::to_string(i), op, i % 2 ? "robot_1" : "robot_2"}}};
  };
  {
    Bridge b(path, 16);  // compacted while running
    b.command(select(0, "bob"));
    for (int i = 0; i < 1500; ++i) b.command(select(i));
    EXPECT_GT(b.journal->compactions(), 0u);
  }
  Bridge r(path);
  EXPECT_TRUE(r.replay.problems.empty());
  EXPECT_EQ(r.gateway.tracker().ledger().verdicts_kept(), 1001u) << "alice's newest 1000 and bob's one";
  const auto newest = r.command(select(1499));
  EXPECT_TRUE(newest[0].accepted && is_replay(newest[0])) << newest[0].reason;
  EXPECT_EQ(newest[0].detail, "controlling robot_1");
  const auto oldest_kept = r.command(select(500));
  EXPECT_TRUE(oldest_kept[0].accepted && is_replay(oldest_kept[0])) << oldest_kept[0].reason;
  const auto forgotten = r.command(select(499));
  EXPECT_FALSE(forgotten[0].accepted);
  EXPECT_NE(forgotten[0].reason.find("replay: command id 's-499' was answered before and is not applied again"),
            std::string::npos) << forgotten[0].reason;
  EXPECT_TRUE(r.command(select(0, "bob"))[0].accepted) << "bob's verdict is his own";
  EXPECT_EQ(r.gateway.controlled_robot(), "") << "no replay selected a robot (a restart selects none)";
}

// A journal written before command digests were versioned (f39fa8e, by the bridge of that commit:
// version-1 digests, over a hand-written form, in "commands" records without "digests"). After
// the update its ids are still known: a re-send of each gets the verdict it got, not applied again.
// Their digests cannot be computed again, so they restore as unknown; new ids get version 2.
constexpr const char* kVersion1Journal = R"(57013b8b {"v":1,"seq":1,"mission":"m1-test"}
bc876ccd {"v":1,"seq":2,"kind":"commands","ids":[["alice","w-1","48756264ddd23112"]]}
5a74bb02 {"v":1,"seq":3,"kind":"commands","ids":[["alice","w-2","9e0e63078fc0ee14"]]}
49a6e163 {"v":1,"seq":4,"kind":"commands","ids":[["alice","m-1","8f20d4f1ab0c847c"]]}
a0c94f21 {"v":1,"seq":5,"kind":"counts","operator":"alice","rejected":0,"entries":[["robot_2","waypoint_add",1]]}
bee3d31e {"v":1,"seq":6,"kind":"verdicts","replies":[["alice","w-1",true,"waypoint","robot_2","",""]]}
bc1968af {"v":1,"seq":7,"kind":"counts","operator":"alice","rejected":1,"entries":[["robot_2","waypoint_add",1]]}
e100d996 {"v":1,"seq":8,"kind":"verdicts","replies":[["alice","w-2",false,"waypoint","robot_2","no path",""]]}
a063293a {"v":1,"seq":9,"kind":"counts","operator":"alice","rejected":1,"entries":[["robot_1","weight_set",1],["robot_2","waypoint_add",1]]}
91b391ab {"v":1,"seq":10,"kind":"verdicts","replies":[["alice","m-1",true,"mode","robot_1","",""]]}
)";

TEST(BridgeJournal, AJournalWithVersion1DigestsStillRecognisesItsIdsAfterTheUpdate) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  std::ofstream(path) << kVersion1Journal;
  const OperatorCommand w1 = WaypointCommand{{"w-1", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(3, 3)}, 0};
  const OperatorCommand w2 = WaypointCommand{{"w-2", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(4, 4)}, 0};
  const OperatorCommand m1 =
      ModeCommand{{"m-1", "alice", "robot_1"}, ModeAction::kSetWeight, controller::Mode::kWeighted, 0.7, false};
  {
    Bridge r(path);
    EXPECT_TRUE(r.replay.problems.empty()) << r.replay.problems.front();
    ASSERT_EQ(r.replay.state.command_ids.size(), 3u);
    for (const auto& e : r.replay.state.command_ids) EXPECT_EQ(e.digest, "") << e.command_id << ": version 1, unknown";
    const auto a = r.command(w1);
    ASSERT_EQ(a.size(), 1u) << "answered at once, not forwarded again";
    EXPECT_TRUE(a[0].accepted);
    EXPECT_TRUE(is_replay(a[0]));
    EXPECT_EQ(r.command(w2).at(0).reason, "replay: no path");
    EXPECT_TRUE(is_replay(r.command(m1).at(0)));
    EXPECT_EQ(r.gateway.pending(), 0u);
    EXPECT_TRUE(r.command(WaypointCommand{{"w-3", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(5, 5)}, 0}).empty())
        << "a new id is forwarded";
    ASSERT_TRUE(r.verdict("w-3", "alice", true)[0].accepted);
  }
  // What the updated bridge appended names its version: after another restart w-3's digest is
  // known again, so another command under its id is refused, while its own re-send is a replay.
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"digests\":2"), std::string::npos) << text;
  Bridge again(path);
  EXPECT_TRUE(is_replay(again.command(w1).at(0)));
  EXPECT_TRUE(is_replay(again.command(WaypointCommand{{"w-3", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(5, 5)}, 0}).at(0)));
  const auto other = again.command(WaypointCommand{{"w-3", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(6, 6)}, 0});
  ASSERT_EQ(other.size(), 1u);
  EXPECT_FALSE(other[0].accepted);
  EXPECT_FALSE(is_replay(other[0])) << other[0].reason;
}

// Control: the same records named as version 2 keep their digests, which this version's digest
// of the same commands does not match: the version, not the decoder, is what restores them as unknown.
TEST(BridgeJournal, ControlVersion1DigestsReadAsTheCurrentVersionDoNotMatch) {
  usar::testing::TempDir dir("usar_bridge_journal");
  const std::string path = (dir / "bridge.journal").string();
  {
    std::istringstream old(kVersion1Journal);
    std::ofstream out(path);
    for (std::string line; std::getline(old, line);) {
      const journal::Unframed u = journal::unframe(line);
      ASSERT_TRUE(u.record.has_value()) << line;
      journal::Json rec = *u.record;
      if (rec.value("kind", "") == "commands") rec["digests"] = kCommandDigestVersion;
      out << journal::frame(rec) << "\n";
    }
  }
  Bridge r(path);
  ASSERT_EQ(r.replay.state.command_ids.size(), 3u);
  EXPECT_EQ(r.replay.state.command_ids[0].digest, "48756264ddd23112");
  const auto a = r.command(WaypointCommand{{"w-1", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(3, 3)}, 0});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_FALSE(a[0].accepted) << "taken for another command under the same id";
  EXPECT_FALSE(is_replay(a[0]));
}

}  // namespace
}  // namespace usar::bridge
