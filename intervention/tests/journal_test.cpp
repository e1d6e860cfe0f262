// The alert journal: record format, damaged and truncated records, replay, appending after a torn write.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "intervention/core/journal.h"
#include "intervention/core/intervention_service.h"
#include "intervention/tests/recording.h"
#include "tests/support/temp_dir.h"

namespace usar::intervention {
namespace {

namespace fs = std::filesystem;

Alert sample_alert(std::uint64_t id = 7) {
  Alert a;
  a.id = id;
  a.robot_id = "robot_2";
  a.recogniser = "stuck_strict";
  a.kind = "stuck";
  a.severity = Severity::kCritical;
  a.state = AlertState::kAcknowledged;
  a.message = "robot_2 is \"stuck\"\n\tat a wall \\ corner, 3\xc2\xb0 off";
  a.evidence = {{"moved_m", 0.0012345678901234567}, {"bad", NAN}, {"big", 1e300}};
  a.raised_tick = 1234567890123ull;
  a.raised_at = SimTime{123456789012345678};
  a.acknowledged_at = SimTime{-5};
  a.acknowledged_by = "alice";
  a.escalations = 2;
  a.escalated_by = {"operator_neglect"};
  return a;
}

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (dir_ / "sub" / "alerts.journal").string();
  }
  std::string read_all() const {
    std::ifstream f(path_);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  void append_raw(const std::string& s) const { std::ofstream(path_, std::ios::app | std::ios::binary) << s; }
  testing::TempDir dir_{"usar_journal_test", testing::TempDir::Start::kAbsent};
  std::string path_;
};

TEST(JournalFormat, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0u);
}

TEST(JournalFormat, ARecordIsOneLineAndRoundTripsExactly) {
  JournalRecord r{42, {AlertEventKind::kEscalated, SimTime{987654321}, "operator_neglect", "a \"note\"", sample_alert()}};
  const std::string line = encode_record(r);
  ASSERT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "one line";
  const DecodedRecord d = decode_record(std::string_view(line).substr(0, line.size() - 1));
  ASSERT_TRUE(d.record) << d.error;
  const JournalRecord& g = *d.record;
  EXPECT_EQ(g.seq, 42u);
  EXPECT_EQ(g.event.kind, AlertEventKind::kEscalated);
  EXPECT_EQ(g.event.at, SimTime{987654321});
  EXPECT_EQ(g.event.by, "operator_neglect");
  EXPECT_EQ(g.event.note, "a \"note\"");
  const Alert& a = g.event.alert;
  const Alert want = sample_alert();
  EXPECT_EQ(a.id, want.id);
  EXPECT_EQ(a.robot_id, want.robot_id);
  EXPECT_EQ(a.recogniser, want.recogniser);
  EXPECT_EQ(a.kind, want.kind);
  EXPECT_EQ(a.severity, want.severity);
  EXPECT_EQ(a.state, want.state);
  EXPECT_EQ(a.message, want.message);
  ASSERT_EQ(a.evidence.size(), 3u);
  EXPECT_EQ(a.evidence[0].value, want.evidence[0].value) << "doubles round-trip bit for bit";
  EXPECT_TRUE(std::isnan(a.evidence[1].value)) << "NaN is written as null";
  EXPECT_EQ(a.evidence[2].value, 1e300);
  EXPECT_EQ(a.raised_tick, want.raised_tick);
  EXPECT_EQ(a.raised_at, want.raised_at) << "64-bit nanoseconds exactly";
  EXPECT_EQ(a.acknowledged_at, want.acknowledged_at);
  EXPECT_EQ(a.acknowledged_by, "alice");
  EXPECT_EQ(a.escalations, 2u);
  EXPECT_EQ(a.escalated_by, want.escalated_by);
}

TEST(JournalFormat, DamagedRecordsAreRefusedWithAReasonNeverACrash) {
  JournalRecord r{1, {AlertEventKind::kRaised, SimTime{1}, "auto", "", sample_alert()}};
  std::string line = encode_record(r);
  line.pop_back();
  std::string flipped = line;
  flipped[40] = flipped[40] == 'a' ? 'b' : 'a';
  EXPECT_NE(decode_record(flipped).error.find("checksum mismatch"), std::string::npos);
  EXPECT_NE(decode_record("garbage").error.find("not a journal record"), std::string::npos);
  EXPECT_NE(decode_record("zzzzzzzz {}").error.find("not 8 hex digits"), std::string::npos);
  // Every prefix of a record (a torn write) is refused, none crashes.
  for (std::size_t n = 0; n < line.size(); ++n) EXPECT_FALSE(decode_record(line.substr(0, n)).record) << n;
  // Well-formed JSON with the right checksum but wrong fields.
  auto signed_line = [](const std::string& json) {
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x", crc32(json));
    return std::string(crc) + " " + json;
  };
  EXPECT_NE(decode_record(signed_line("[1,2]")).error.find("not a JSON object"), std::string::npos);
  EXPECT_NE(decode_record(signed_line("{\"v\":2,\"seq\":1}")).error.find("field"), std::string::npos);
  const std::string v2 = line.substr(9);
  std::string bumped = v2;
  bumped.replace(bumped.find("\"v\":1"), 5, "\"v\":9");
  EXPECT_NE(decode_record(signed_line(bumped)).error.find("version 9"), std::string::npos);
  std::string nested = "{\"a\":";
  for (int i = 0; i < 100; ++i) nested += "[";
  EXPECT_NE(decode_record(signed_line(nested)).error.find("too deep"), std::string::npos);
}

TEST_F(JournalTest, AMissingJournalIsEmpty) {
  const JournalReplay r = read_journal(path_);
  EXPECT_FALSE(r.exists);
  EXPECT_TRUE(r.alerts.empty());
  EXPECT_TRUE(r.problems.empty());
}

TEST_F(JournalTest, ReplayKeepsTheNewestStateOfEveryAlert) {
  {
    FileJournal j(path_, true, 1, false);
    Alert a = sample_alert(1);
    a.state = AlertState::kRaised;
    j.append({AlertEventKind::kRaised, SimTime{10}, "auto", "", a});
    Alert b = sample_alert(2);
    b.state = AlertState::kRaised;
    j.append({AlertEventKind::kRaised, SimTime{20}, "auto", "", b});
    a.state = AlertState::kResolved;
    a.resolved_by = "alice";
    j.append({AlertEventKind::kResolved, SimTime{30}, "alice", "done", a});
  }
  const JournalReplay r = read_journal(path_);
  EXPECT_TRUE(r.exists);
  EXPECT_TRUE(r.problems.empty());
  EXPECT_EQ(r.records, 3u);
  EXPECT_EQ(r.last_seq, 3u);
  EXPECT_EQ(r.max_alert_id, 2u);
  ASSERT_EQ(r.alerts.size(), 2u);
  EXPECT_EQ(r.alerts[0].id, 1u);
  EXPECT_EQ(r.alerts[0].state, AlertState::kResolved);
  EXPECT_EQ(r.alerts[0].resolved_by, "alice");
  EXPECT_EQ(r.alerts[1].state, AlertState::kRaised);
}

TEST_F(JournalTest, ACorruptLineAndATruncatedTailAreReportedAndSkipped) {
  {
    FileJournal j(path_, false, 1, false);
    Alert a = sample_alert(1);
    a.state = AlertState::kRaised;
    j.append({AlertEventKind::kRaised, SimTime{10}, "auto", "", a});
  }
  append_raw("this line was overwritten by a disk error\n");
  {
    FileJournal j(path_, false, 2, false);
    Alert b = sample_alert(2);
    b.state = AlertState::kRaised;
    j.append({AlertEventKind::kRaised, SimTime{20}, "auto", "", b});
  }
  // A third record cut short by kill -9 in the middle of write().
  JournalRecord torn{3, {AlertEventKind::kRaised, SimTime{30}, "auto", "", sample_alert(3)}};
  append_raw(encode_record(torn).substr(0, 57));
  JournalReplay r = read_journal(path_);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_NE(r.problems[0].find(":2: not a journal record"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[1].find(":4: truncated record (57 bytes"), std::string::npos) << r.problems[1];
  EXPECT_TRUE(r.ends_mid_line);
  ASSERT_EQ(r.alerts.size(), 2u);
  EXPECT_EQ(r.max_alert_id, 2u);
  // Appending after the torn tail: a newline first, so the new record stands on its own line.
  {
    FileJournal j(path_, true, r.last_seq + 1, r.ends_mid_line);
    Alert c = sample_alert(4);
    j.append({AlertEventKind::kRaised, SimTime{40}, "auto", "", c});
  }
  r = read_journal(path_);
  EXPECT_FALSE(r.ends_mid_line);
  ASSERT_EQ(r.alerts.size(), 3u) << read_all();
  EXPECT_EQ(r.alerts[2].id, 4u);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_NE(r.problems[1].find(":4: checksum mismatch"), std::string::npos)
      << "the torn line stays isolated: " << r.problems[1];
}

TEST_F(JournalTest, AnUnwritablePathFailsAtConstructionWithThePath) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "x";
  const std::string bad = (dir_ / "file" / "alerts.journal").string();
  try {
    FileJournal j(bad, true, 1, false);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

Alert alert_of(std::uint64_t id, const std::string& robot, const std::string& recogniser, bool open) {
  Alert a = sample_alert(id);
  a.robot_id = robot;
  a.recogniser = recogniser;
  a.state = open ? AlertState::kRaised : AlertState::kResolved;
  a.resolved_by = open ? "" : "alice";
  return a;
}

std::set<std::uint64_t> ids_of(const std::vector<Alert>& v) {
  std::set<std::uint64_t> s;
  for (const auto& a : v) s.insert(a.id);
  return s;
}

TEST(JournalCompaction, KeepsWhatARestartNeedsAndNothingElse) {
  JournalReplay r;
  r.exists = true;
  r.alerts = {alert_of(1, "robot_1", "stuck", false), alert_of(2, "robot_1", "stuck", false),
              alert_of(3, "robot_1", "stuck", true),  alert_of(4, "robot_2", "confused", false),
              alert_of(5, "robot_3", "stuck", false), alert_of(6, "robot_3", "stuck", false)};
  r.max_alert_id = 6;
  // Open 3; the newest resolved (6); the newest of each track (3, 4, 6); the highest id (6).
  EXPECT_EQ(ids_of(journal_keep_set(r, 1)), (std::set<std::uint64_t>{3, 4, 6}));
  EXPECT_EQ(ids_of(journal_keep_set(r, 0)), (std::set<std::uint64_t>{3, 4, 6}));
  EXPECT_EQ(ids_of(journal_keep_set(r, 3)), (std::set<std::uint64_t>{3, 4, 5, 6}));
  // A restart from the kept alerts restores what a restart from all of them does.
  for (int history : {0, 1, 3}) {
    AlertManager all(history), kept(history);
    all.restore(r.alerts, r.max_alert_id + 1);
    kept.restore(journal_keep_set(r, history), r.max_alert_id + 1);
    std::set<std::uint64_t> a, k;
    for (const auto& [id, x] : all.alerts()) a.insert(id);
    for (const auto& [id, x] : kept.alerts()) k.insert(id);
    EXPECT_EQ(a, k) << history;
    EXPECT_EQ(all.next_id(), kept.next_id()) << history;
  }
}

TEST_F(JournalTest, CompactionRewritesTheJournalAtomicallyAndAppendingContinues) {
  {
    FileJournal j(path_, false, 1, false);
    for (int round = 0; round < 5; ++round)
      for (std::uint64_t id = 1; id <= 3; ++id) {
        Alert a = alert_of(id, "robot_" + std::to_string(id), "stuck", round < 4 || id == 2);
        j.append({round < 4 ? AlertEventKind::kRaised : AlertEventKind::kResolved, SimTime{round}, "auto", "", a});
      }
  }
  append_raw("00000000 {damaged}\n");
  const std::string before = read_all();
  const JournalReplay r = read_journal(path_);
  ASSERT_EQ(r.records, 15u);
  ASSERT_EQ(r.problems.size(), 1u);
  const auto keep = journal_keep_set(r, 200);
  ASSERT_EQ(keep.size(), 3u);
  const std::uint64_t next = compact_journal(path_, keep, r.last_seq + 1);
  EXPECT_EQ(next, r.last_seq + 1 + 3);
  EXPECT_FALSE(fs::exists(path_ + ".tmp"));
  {
    std::ifstream old(path_ + ".1");
    std::stringstream ss;
    ss << old.rdbuf();
    EXPECT_EQ(ss.str(), before);  // the previous generation, whole
  }
  const JournalReplay c = read_journal(path_);
  EXPECT_TRUE(c.problems.empty());
  EXPECT_EQ(c.records, 3u);
  EXPECT_EQ(c.max_alert_id, 3u);
  ASSERT_EQ(c.alerts.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.alerts[i].id, r.alerts[i].id);
    EXPECT_EQ(c.alerts[i].state, r.alerts[i].state);
    EXPECT_EQ(c.alerts[i].message, r.alerts[i].message);
  }
  EXPECT_EQ(c.alerts[1].state, AlertState::kRaised);  // alert 2 stayed open
  {
    FileJournal j(path_, true, next, false);
    j.append({AlertEventKind::kResolved, SimTime{99}, "alice", "", alert_of(2, "robot_2", "stuck", false)});
  }
  const JournalReplay after = read_journal(path_);
  EXPECT_EQ(after.records, 4u);
  EXPECT_EQ(after.last_seq, next);
  EXPECT_EQ(after.alerts[1].state, AlertState::kResolved);
}

TEST_F(JournalTest, CompactingIntoAnUnwritableFolderFailsWithThePath) {
  const std::string bad = (dir_ / "missing" / "deeper" / "alerts.journal").string();
  try {
    compact_journal(bad, {sample_alert(1)}, 1);
    FAIL() << "compaction into a missing folder succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ".tmp"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace usar::intervention

namespace usar::intervention {
namespace {

// An hour of a condition that comes and goes every 3 s (victim_spotted without its hold-off,
// 1200 alerts): the service journals each event and compacts past `compact_kib`.
struct LongRun {
  std::uint64_t max_bytes = 0, final_bytes = 0, compactions = 0, raised = 0, next_id = 0;
};
LongRun long_run(const std::string& path, int compact_kib) {
  InterventionConfig cfg;
  RecogniserConfig vs = test::config_of("victim_spotted");
  vs.hold_off_s = 0.0;
  vs.clear_after_cycles = 5;
  cfg.recognisers = {vs};
  cfg.journal_compact_kib = compact_kib;
  cfg.resolved_history = 5;
  FileJournal journal(path, false, 1, false, "m1-long");
  InterventionService s(cfg, &journal);
  ServiceOutput out;
  LongRun r;
  ObjectOfInterest o;
  o.position = Vec2(5, 0);
  o.range = 4.0;
  for (Tick k = 0; k < 36000; ++k) {
    s.on_frame({"robot_1", k, SimTime::from_seconds(static_cast<double>(k) * 0.1), {}, 0, 0, {}}, out);
    s.on_candidates({"robot_1", k, (k / 15) % 2 == 0 ? std::vector<ObjectOfInterest>{o} : std::vector<ObjectOfInterest>{}},
                    out);
    s.on_command({"robot_1", k, {}}, out);
    for (std::size_t i = 0; i < out.kinds.size(); ++i) r.raised += out.kinds[i] == AlertEventKind::kRaised ? 1 : 0;
    out.clear();
    r.max_bytes = std::max(r.max_bytes, journal.size_bytes());
  }
  r.final_bytes = journal.size_bytes();
  r.compactions = s.journal_compactions();
  r.next_id = s.alerts().next_id();
  return r;
}

TEST(RunningCompaction, AnHourOfAlertsKeepsTheJournalBoundedAndARestartRestoresTheSameState) {
  testing::TempDir dir("usar_journal_running", testing::TempDir::Start::kEmpty);
  const std::string path = (dir / "alerts.journal").string();
  const LongRun r = long_run(path, 16);
  EXPECT_GE(r.raised, 1000u) << "the run churns";
  EXPECT_GT(r.compactions, 10u);
  EXPECT_LE(r.max_bytes, 16u * 1024u + 2048u) << "bounded: the threshold plus the record that crossed it";
  EXPECT_EQ(fs::file_size(path), r.final_bytes);
  const JournalReplay replay = read_journal(path);
  EXPECT_TRUE(replay.problems.empty());
  EXPECT_EQ(replay.mission, "m1-long");
  EXPECT_EQ(replay.max_alert_id + 1, r.next_id) << "ids continue above the newest";
  // The numbering runs on across compactions, without a gap.
  const journal::Replay raw = journal::read(path, "the alert journal");
  for (std::size_t i = 1; i < raw.entries.size(); ++i) EXPECT_EQ(raw.entries[i].seq, raw.entries[i - 1].seq + 1);
  EXPECT_GT(raw.entries.front().seq, 1000u) << "numbers are not reused after a compaction";
}

TEST(RunningCompaction, ControlWithoutReachingTheThresholdTheJournalGrowsWithTheRun) {
  testing::TempDir dir("usar_journal_running", testing::TempDir::Start::kEmpty);
  const LongRun r = long_run((dir / "alerts.journal").string(), 1 << 20);
  EXPECT_EQ(r.compactions, 0u);
  EXPECT_GT(r.final_bytes, 500u * 1024u) << "about 600 bytes per event";
}

}  // namespace
}  // namespace usar::intervention
