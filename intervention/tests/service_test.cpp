// The whole service without DDS: recorded runs in, alerts, attention and replies out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "intervention/core/intervention_service.h"
#include "intervention/core/recogniser_types.h"
#include "intervention/tests/recording.h"
#include "tests/support/temp_dir.h"

namespace usar::intervention {
namespace {

namespace fs = std::filesystem;

/// Collects what the service published.
struct Sink {
  std::vector<Alert> alerts;
  std::vector<AlertEventKind> kinds;
  std::vector<std::uint64_t> retired;
  std::vector<AttentionState> attention;
  std::vector<CommandReplyOutput> replies;
  std::vector<std::string> warnings;
  void take(ServiceOutput& o) {
    ASSERT_EQ(o.alerts.size(), o.kinds.size());
    alerts.insert(alerts.end(), o.alerts.begin(), o.alerts.end());
    kinds.insert(kinds.end(), o.kinds.begin(), o.kinds.end());
    retired.insert(retired.end(), o.retired.begin(), o.retired.end());
    attention.insert(attention.end(), o.attention.begin(), o.attention.end());
    replies.insert(replies.end(), o.replies.begin(), o.replies.end());
    warnings.insert(warnings.end(), o.warnings.begin(), o.warnings.end());
    o.clear();
  }
  std::vector<Alert> raised(const std::string& recogniser, const std::string& robot = "") const {
    std::vector<Alert> out;
    for (std::size_t i = 0; i < alerts.size(); ++i)
      if (kinds[i] == AlertEventKind::kRaised && alerts[i].recogniser == recogniser &&
          (robot.empty() || alerts[i].robot_id == robot))
        out.push_back(alerts[i]);
    return out;
  }
  std::vector<AttentionLevel> levels(const std::string& robot) const {
    std::vector<AttentionLevel> out;
    for (const auto& s : attention)
      if (s.robot_id == robot && (out.empty() || out.back() != s.level)) out.push_back(s.level);
    return out;
  }
};

InterventionConfig config(const std::vector<RecogniserConfig>& extra = {}, const std::vector<std::string>& disabled = {}) {
  InterventionConfig c;
  c.recognisers = default_recognisers();
  for (auto& r : c.recognisers)
    for (const auto& d : disabled)
      if (r.name == d) r.enabled = false;
  for (const auto& r : extra) c.recognisers.push_back(r);
  return c;
}

/// Replays a usar_record_perception CSV into the service, rows in arrival order.
void replay_csv(InterventionService& s, Sink& sink, const std::string& path, Tick until = ~Tick{0}, Tick from = 0) {
  ServiceOutput out;
  for (const test::RecordedRow& r : test::read_recording(path)) {
    if (r.tick() > until) break;
    if (r.tick() < from) continue;
    if (r.is_frame)
      s.on_frame(r.frame, out);
    else
      s.on_command(r.command, out);
    sink.take(out);
  }
}

const std::string kCorner = test::data_file("corner_run.csv");

// Lockstep progress: a tick is evaluated for the whole team once every known robot's cycle of it
// was evaluated (its command came, or the next frame did).
TEST(Service, EvaluatedThroughIsTheTeamsSlowestEvaluatedCycle) {
  InterventionService s(config(), nullptr);
  ServiceOutput out;
  auto frame = [&](const std::string& robot, Tick k) {
    FrameInput in;
    in.robot_id = robot;
    in.tick = k;
    in.stamp = tick_start(k, 0.1);
    s.on_frame(in, out);
  };
  EXPECT_FALSE(s.evaluated_through()) << "no robot yet";
  frame("r1", 0);
  EXPECT_FALSE(s.evaluated_through()) << "tick 0 not evaluated";
  s.on_command({"r1", 0, Velocity{0.1, 0.0}}, out);
  ASSERT_TRUE(s.evaluated_through());
  EXPECT_EQ(*s.evaluated_through(), 0u);
  frame("r2", 0);
  EXPECT_FALSE(s.evaluated_through()) << "r2 has not evaluated a cycle";
  frame("r1", 1);
  s.on_command({"r1", 1, Velocity{0.1, 0.0}}, out);
  s.on_command({"r2", 0, Velocity{0.1, 0.0}}, out);
  EXPECT_EQ(*s.evaluated_through(), 0u) << "r2 is at tick 0";
  frame("r2", 1);  // r2's tick 0 closed already; tick 1 is open until its command
  EXPECT_EQ(*s.evaluated_through(), 0u);
  s.on_command({"r2", 1, Velocity{0.1, 0.0}}, out);
  EXPECT_EQ(*s.evaluated_through(), 1u);
}

TEST(Service, RecordedCornerRunRaisesAndResolvesOneStuckAlertAndTheAttentionFollows) {
  InterventionService s(config(), nullptr);
  Sink sink;
  replay_csv(s, sink, kCorner);
  const auto stuck = sink.raised("stuck");
  ASSERT_EQ(stuck.size(), 1u);
  EXPECT_EQ(stuck[0].robot_id, "robot_1");
  EXPECT_EQ(stuck[0].id, 1u);
  ASSERT_NE(s.alerts().find(1), nullptr);
  EXPECT_EQ(s.alerts().find(1)->state, AlertState::kResolved);
  EXPECT_TRUE(sink.raised("controller_offline").empty()) << "commands alone are answers";
  EXPECT_TRUE(sink.raised("confused").empty());
  EXPECT_EQ(sink.levels("robot_1"),
            (std::vector<AttentionLevel>{AttentionLevel::kOk, AttentionLevel::kNeedsAttention, AttentionLevel::kOk}));
  EXPECT_EQ(sink.levels("robot_2"), (std::vector<AttentionLevel>{AttentionLevel::kOk}));
  EXPECT_GE(s.memory_depth(), 21u) << "stuck looks back up to 20 cycles: the memory grows to fit";
}

TEST(Service, ASecondStuckRecogniserUnderAnotherNameRaisesItsOwnAlertAndADisabledOneNone) {
  RecogniserConfig patient = test::config_of("stuck");
  patient.name = "stuck_patient";
  patient.raise_after_cycles = 15;
  patient.severity = Severity::kCritical;
  {
    InterventionService s(config({patient}), nullptr);
    Sink sink;
    replay_csv(s, sink, kCorner);
    const auto fast = sink.raised("stuck"), slow = sink.raised("stuck_patient");
    ASSERT_EQ(fast.size(), 1u);
    ASSERT_EQ(slow.size(), 1u);
    EXPECT_EQ(slow[0].kind, "stuck");
    EXPECT_EQ(slow[0].severity, Severity::kCritical);
    EXPECT_EQ(slow[0].raised_tick, fast[0].raised_tick + 12) << "15 cycles instead of 3";
  }
  {
    InterventionService s(config({patient}, {"stuck"}), nullptr);
    Sink sink;
    replay_csv(s, sink, kCorner);
    EXPECT_TRUE(sink.raised("stuck").empty());
    EXPECT_EQ(sink.raised("stuck_patient").size(), 1u);
    EXPECT_EQ(s.recogniser_names().size(), 6u);
  }
}

TEST(Service, MisconfiguredRecognisersAreRefusedAtConstruction) {
  RecogniserConfig bad = test::config_of("stuck");
  bad.name = "stuck_bad";
  bad.params.set("tolerance_m", -1);
  EXPECT_THROW(InterventionService(config({bad}), nullptr), std::invalid_argument);
  RecogniserConfig twice = test::config_of("stuck");
  EXPECT_THROW(InterventionService(config({twice}), nullptr), std::invalid_argument) << "the name 'stuck' twice";
  RecogniserConfig unknown;
  unknown.name = "x";
  unknown.type = "clairvoyance";
  EXPECT_THROW(InterventionService(config({unknown}), nullptr), std::invalid_argument);
}

class Commands : public ::testing::Test {
 protected:
  void SetUp() override {
    replay_csv(service_, sink_, kCorner, 60);  // robot_1 is stuck: alert #1 open
    ASSERT_EQ(sink_.raised("stuck").size(), 1u);
  }
  CommandReplyOutput send(const std::string& id, std::uint64_t alert, AlertAction action,
                          const std::string& op = "alice") {
    ServiceOutput out;
    service_.on_alert_command({id, op, alert, action, "note"}, out);
    EXPECT_EQ(out.replies.size(), 1u) << "exactly one reply per command";
    sink_.take(out);
    return sink_.replies.back();
  }
  InterventionService service_{config(), nullptr};
  Sink sink_;
};

TEST_F(Commands, AcknowledgeAndResolveAreAnsweredOnceEachAndRefusalsSayWhy) {
  auto r = send("c1", 99, AlertAction::kAcknowledge);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.command_id, "c1");
  EXPECT_EQ(r.operator_id, "alice");
  EXPECT_NE(r.reason.find("no alert #99"), std::string::npos) << r.reason;
  r = send("c2", 1, AlertAction::kAcknowledge);
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.robot_id, "robot_1");
  EXPECT_EQ(sink_.alerts.back().state, AlertState::kAcknowledged);
  EXPECT_EQ(sink_.alerts.back().acknowledged_by, "alice");
  EXPECT_EQ(sink_.attention.back().level, AttentionLevel::kNeedsAttention) << "acknowledged is still open";
  r = send("c3", 1, AlertAction::kResolve, "bob");
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(sink_.alerts.back().resolved_by, "bob");
  EXPECT_EQ(sink_.attention.back().level, AttentionLevel::kOk);
  r = send("c4", 1, AlertAction::kResolve, "bob");
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("already resolved"), std::string::npos) << r.reason;
  r = send("", 1, AlertAction::kResolve);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("no command_id"), std::string::npos) << r.reason;
  r = send("c5", 1, AlertAction::kUnknown);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("unknown alert action"), std::string::npos) << r.reason;
  EXPECT_EQ(sink_.replies.size(), 6u);
  // Resolved by an operator while still wedged: the rest of the run raises no new stuck alert.
  const std::size_t before = sink_.raised("stuck").size();
  replay_csv(service_, sink_, kCorner);
  EXPECT_EQ(sink_.raised("stuck").size(), before);
}

class Restart : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (dir_ / "alerts.journal").string();
  }
  testing::TempDir dir_{"usar_service_test", testing::TempDir::Start::kAbsent};
  std::string path_;
};

TEST_F(Restart, ARestartedServiceRestoresOpenAlertsWithTheirIdsAndTimesAndRaisesNoDuplicate) {
  Alert before;
  {
    FileJournal j(path_, false, 1, false);
    InterventionService s(config(), &j);
    Sink sink;
    replay_csv(s, sink, kCorner, 60);
    ASSERT_EQ(sink.raised("stuck").size(), 1u);
    before = sink.raised("stuck")[0];
    ServiceOutput out;
    s.on_alert_command({"c1", "alice", before.id, AlertAction::kAcknowledge, ""}, out);
    ASSERT_TRUE(out.replies[0].accepted);
  }  // "killed": nothing but the journal survives
  const JournalReplay replay = read_journal(path_);
  ASSERT_TRUE(replay.problems.empty());
  FileJournal j(path_, false, replay.last_seq + 1, replay.ends_mid_line);
  InterventionService s(config(), &j);
  Sink sink;
  ServiceOutput out;
  s.restore(replay, out);
  sink.take(out);
  ASSERT_EQ(sink.alerts.size(), 1u) << "republished for late joiners";
  const Alert a = sink.alerts[0];
  EXPECT_EQ(a.id, before.id);
  EXPECT_EQ(a.raised_at, before.raised_at);
  EXPECT_EQ(a.raised_tick, before.raised_tick);
  EXPECT_EQ(a.message, before.message);
  EXPECT_EQ(a.state, AlertState::kAcknowledged);
  EXPECT_EQ(a.acknowledged_by, "alice");
  ASSERT_FALSE(sink.attention.empty());
  EXPECT_EQ(sink.attention.back().level, AttentionLevel::kNeedsAttention);
  // The robot is still wedged: no second alert; when it backs out the restored one resolves.
  sink = Sink{};
  replay_csv(s, sink, kCorner, ~Tick{0}, 61);
  for (const auto& d : sink.raised("stuck")) ADD_FAILURE() << "duplicate #" << d.id << " at tick " << d.raised_tick << ": " << d.message;
  ASSERT_NE(s.alerts().find(before.id), nullptr);
  EXPECT_EQ(s.alerts().find(before.id)->state, AlertState::kResolved);
  EXPECT_EQ(s.alerts().next_id(), before.id + 1);
}

TEST_F(Restart, OpenAlertsOfRecognisersNoLongerConfiguredAreResolvedWithAWarning) {
  {
    FileJournal j(path_, false, 1, false);
    InterventionService s(config(), &j);
    Sink sink;
    replay_csv(s, sink, kCorner, 60);
  }
  const JournalReplay replay = read_journal(path_);
  InterventionService s(config({}, {"stuck"}), nullptr);
  ServiceOutput out;
  s.restore(replay, out);
  Sink sink;
  sink.take(out);
  ASSERT_EQ(sink.warnings.size(), 1u);
  EXPECT_NE(sink.warnings[0].find("no enabled recogniser 'stuck'"), std::string::npos) << sink.warnings[0];
  EXPECT_EQ(s.alerts().find(1)->state, AlertState::kResolved);
}

TEST_F(Restart, AFailingJournalDoesNotStopAlertsButIsReported) {
  struct Broken : AlertJournal {
    void append(const AlertEvent&) override { throw std::runtime_error("disk full"); }
  } broken;
  InterventionService s(config(), &broken);
  Sink sink;
  replay_csv(s, sink, kCorner, 60);
  EXPECT_EQ(sink.raised("stuck").size(), 1u);
  ASSERT_FALSE(sink.warnings.empty());
  EXPECT_NE(sink.warnings[0].find("disk full"), std::string::npos);
  EXPECT_GT(s.journal_failures(), 0u);
}

TEST(Service, LostLivelinessTakesEveryRobotOfThatWriterOfflineAtOnce) {
  InterventionService s(config(), nullptr);
  Sink sink;
  ServiceOutput out;
  for (Tick t = 0; t < 20; ++t) {
    for (const char* id : {"robot_1", "robot_2", "robot_3"}) {
      s.on_frame({id, t, SimTime::from_seconds(t * 0.1), {}, 0, 0, {}}, out);
      const std::string writer = std::string(id) == "robot_3" ? "w2" : "w1";
      s.on_status({id, writer, t, SimTime::from_seconds(t * 0.1), ControlMode::kAutonomous, -1}, out);
      s.on_command({id, t, {}}, out);
    }
    sink.take(out);
  }
  EXPECT_TRUE(sink.raised("controller_offline").empty());
  s.on_writer_liveliness({"w1", false}, out);
  sink.take(out);
  const auto off = sink.raised("controller_offline");
  ASSERT_EQ(off.size(), 2u) << "no new frame needed: raised on the liveliness change";
  EXPECT_EQ(off[0].robot_id, "robot_1");
  EXPECT_EQ(off[1].robot_id, "robot_2");
  EXPECT_EQ(sink.levels("robot_1").back(), AttentionLevel::kOffline);
  EXPECT_EQ(sink.levels("robot_3").back(), AttentionLevel::kOk);
  // The controller comes back (a new process, a new writer).
  for (Tick t = 20; t < 30; ++t) {
    for (const char* id : {"robot_1", "robot_2"}) {
      s.on_frame({id, t, SimTime::from_seconds(t * 0.1), {}, 0, 0, {}}, out);
      s.on_status({id, "w3", t, SimTime::from_seconds(t * 0.1), ControlMode::kAutonomous, -1}, out);
      s.on_command({id, t, {}}, out);
    }
    sink.take(out);
  }
  EXPECT_EQ(s.alerts().find(off[0].id)->state, AlertState::kResolved);
  EXPECT_EQ(sink.levels("robot_1").back(), AttentionLevel::kOk);
  s.on_writer_liveliness({"w1", false}, out);  // the old writer is forgotten
  EXPECT_TRUE(out.alerts.empty());
}

TEST(Service, TheOperatorsSelectedRobotIsOperatorInControl) {
  InterventionService s(config(), nullptr);
  Sink sink;
  ServiceOutput out;
  s.on_frame({"robot_1", 0, SimTime{}, {}, 0, 0, {}}, out);
  s.on_fleet({"robot_1"}, out);
  sink.take(out);
  EXPECT_EQ(sink.levels("robot_1"), (std::vector<AttentionLevel>{AttentionLevel::kOk, AttentionLevel::kOperatorInControl}));
  s.on_fleet({""}, out);
  sink.take(out);
  EXPECT_EQ(sink.levels("robot_1").back(), AttentionLevel::kOk);
}

TEST(Service, ACommandThatArrivesBeforeItsFrameIsKept) {
  InterventionService s(config(), nullptr);
  Sink sink;
  ServiceOutput out;
  for (Tick t = 0; t < 12; ++t) {
    s.on_command({"robot_1", t, {0.3, 0.0}}, out);  // first
    s.on_frame({"robot_1", t, SimTime::from_seconds(t * 0.1), {}, 0, 0, {}}, out);
    sink.take(out);
  }
  ASSERT_EQ(sink.raised("stuck").size(), 1u);
  EXPECT_EQ(sink.raised("stuck")[0].raised_tick, 6u);
}

TEST(Service, VictimCandidatesAndRegistryLabelsDriveVictimSpotted) {
  InterventionService s(config(), nullptr);
  Sink sink;
  ServiceOutput out;
  ObjectOfInterest o;
  o.position = Vec2(3, 4);
  o.range = 2.5;
  for (Tick t = 0; t < 40; ++t) {
    s.on_frame({"robot_1", t, SimTime::from_seconds(t * 0.1), {}, 0, 0, {}}, out);
    s.on_candidates({"robot_1", t, {o}}, out);
    if (t == 10) s.on_registry({5, Vec2(3.1, 4.0), VictimLabel::kNegative, false}, out);
    s.on_command({"robot_1", t, {}}, out);
    sink.take(out);
  }
  ASSERT_EQ(sink.raised("victim_spotted").size(), 1u);
  EXPECT_EQ(s.alerts().find(sink.raised("victim_spotted")[0].id)->state, AlertState::kResolved);
}

}  // namespace
}  // namespace usar::intervention
