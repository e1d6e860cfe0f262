// Journals written before the journal moved to nlohmann_json: the exact bytes
// the hand-written encoder produced (doubles as %.17g, control characters as
// \u00xx, raw UTF-8, NaN as null, 64-bit extremes) still load, every field as
// it was written, and a record re-encoded now decodes to the same values.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "intervention/core/journal.h"
#include "tests/support/temp_dir.h"

namespace usar::intervention {
namespace {

namespace fs = std::filesystem;

// Three records as the previous encoder wrote them (raised, escalated, resolved).
const char* const kOldJournal =
    "11e8ff09 {\"v\":1,\"seq\":1,\"event\":\"raised\",\"at_ns\":12000000000,\"by\":\"auto\",\"note\":\""
    "\",\"alert\":{\"id\":3,\"robot\":\"robot_1\",\"recogniser\":\"stuck\",\"kind\":\"stuck\",\"severit"
    "y\":\"warning\",\"state\":\"raised\",\"message\":\"robot_1 has not moved 0.2 m in 10 s\",\"evidenc"
    "e\":[[\"moved_m\",0.10000000000000001],[\"window_s\",10]],\"raised_tick\":120,\"raised_at_ns\":120"
    "00000000,\"acknowledged_at_ns\":0,\"acknowledged_by\":\"\",\"resolved_at_ns\":0,\"resolved_by\":\""
    "\",\"escalations\":0,\"escalated_by\":[]}}\n"
    "a181b2b3 {\"v\":1,\"seq\":2,\"event\":\"escalated\",\"at_ns\":-5,\"by\":\"operator_neglect\",\"not"
    "e\":\"a \\\"note\\\"\",\"alert\":{\"id\":18446744073709551615,\"robot\":\"robot_2\",\"recogniser\""
    ":\"stuck_strict\",\"kind\":\"stuck\",\"severity\":\"critical\",\"state\":\"acknowledged\",\"messag"
    "e\":\"quote \\\" backslash \\\\ tab\\t nl\\n cr\\r bell\\u0008 ff\\u000c ctl\\u0001 del\177 deg"
    "\302\260 euro\342\202\254\",\"evidence\":[[\"tiny\",0.0012345678901234567],[\"nan\",null],[\"big\""
    ",1.0000000000000001e+300],[\"neg\",-2.5000000000000171e-310],[\"int\",3]],\"raised_tick\":12345678"
    "90123,\"raised_at_ns\":-9223372036854775808,\"acknowledged_at_ns\":9223372036854775807,\"acknowled"
    "ged_by\":\"alice\",\"resolved_at_ns\":0,\"resolved_by\":\"\",\"escalations\":4294967295,\"escalate"
    "d_by\":[\"operator_neglect\",\"second\"]}}\n"
    "69b7f5f1 {\"v\":1,\"seq\":3,\"event\":\"resolved\",\"at_ns\":13000000000,\"by\":\"bob\",\"note\":"
    "\"done\",\"alert\":{\"id\":4,\"robot\":\"robot_1\",\"recogniser\":\"stuck\",\"kind\":\"stuck\",\"s"
    "everity\":\"warning\",\"state\":\"resolved\",\"message\":\"robot_1 has not moved 0.2 m in 10 s\","
    "\"evidence\":[],\"raised_tick\":120,\"raised_at_ns\":12000000000,\"acknowledged_at_ns\":0,\"acknow"
    "ledged_by\":\"\",\"resolved_at_ns\":13000000000,\"resolved_by\":\"bob\",\"escalations\":0,\"escala"
    "ted_by\":[]}}\n"
    ;

class OldJournal : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (dir_ / "alerts.journal").string();
    std::ofstream(path_, std::ios::binary) << kOldJournal;
  }
  testing::TempDir dir_{"usar_journal_compat"};
  std::string path_;
};

TEST_F(OldJournal, LoadsWithoutProblems) {
  const JournalReplay r = read_journal(path_);
  EXPECT_TRUE(r.exists);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_FALSE(r.ends_mid_line);
  EXPECT_EQ(r.records, 3u);
  EXPECT_EQ(r.last_seq, 3u);
  EXPECT_EQ(r.max_alert_id, 18446744073709551615ull);
  ASSERT_EQ(r.alerts.size(), 3u);
  EXPECT_EQ(r.alerts[0].id, 3u);
  EXPECT_EQ(r.alerts[1].id, 4u);
  EXPECT_EQ(r.alerts[2].id, 18446744073709551615ull);
}

TEST_F(OldJournal, EveryFieldReadsAsItWasWritten) {
  const JournalReplay r = read_journal(path_);
  ASSERT_EQ(r.alerts.size(), 3u);
  const Alert& a = r.alerts[0];
  EXPECT_EQ(a.robot_id, "robot_1");
  EXPECT_EQ(a.recogniser, "stuck");
  EXPECT_EQ(a.kind, "stuck");
  EXPECT_EQ(a.severity, Severity::kWarning);
  EXPECT_EQ(a.state, AlertState::kRaised);
  EXPECT_EQ(a.message, "robot_1 has not moved 0.2 m in 10 s");
  ASSERT_EQ(a.evidence.size(), 2u);
  EXPECT_EQ(a.evidence[0].name, "moved_m");
  EXPECT_EQ(a.evidence[0].value, 0.1) << "0.10000000000000001 is the double 0.1";
  EXPECT_EQ(a.evidence[1].value, 10.0) << "an integer literal is a number too";
  EXPECT_EQ(a.raised_tick, 120u);
  EXPECT_EQ(a.raised_at, SimTime{12000000000});

  const Alert& b = r.alerts[2];
  EXPECT_EQ(b.severity, Severity::kCritical);
  EXPECT_EQ(b.state, AlertState::kAcknowledged);
  EXPECT_EQ(b.message, "quote \" backslash \\ tab\t nl\n cr\r bell\b ff\f ctl\x01 del\x7f deg\xc2\xb0 euro\xe2\x82\xac");
  ASSERT_EQ(b.evidence.size(), 5u);
  EXPECT_EQ(b.evidence[0].value, 0.0012345678901234567);
  EXPECT_TRUE(std::isnan(b.evidence[1].value)) << "null is NaN";
  EXPECT_EQ(b.evidence[2].value, 1e300);
  EXPECT_EQ(b.evidence[3].value, -2.5e-310) << "a subnormal, bit for bit";
  EXPECT_EQ(b.evidence[4].value, 3.0);
  EXPECT_EQ(b.raised_tick, 1234567890123u);
  EXPECT_EQ(b.raised_at, SimTime{INT64_MIN});
  EXPECT_EQ(b.acknowledged_at, SimTime{INT64_MAX});
  EXPECT_EQ(b.acknowledged_by, "alice");
  EXPECT_EQ(b.escalations, 4294967295u);
  EXPECT_EQ(b.escalated_by, (std::vector<std::string>{"operator_neglect", "second"}));

  const Alert& c = r.alerts[1];
  EXPECT_EQ(c.state, AlertState::kResolved);
  EXPECT_TRUE(c.evidence.empty());
  EXPECT_EQ(c.resolved_at, SimTime{13000000000});
  EXPECT_EQ(c.resolved_by, "bob");
}

TEST_F(OldJournal, TheEventFieldsOfEachRecordRead) {
  std::vector<std::string> lines;
  std::ifstream in(path_);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u);
  const DecodedRecord d = decode_record(lines[1]);
  ASSERT_TRUE(d.record) << d.error;
  EXPECT_EQ(d.record->seq, 2u);
  EXPECT_EQ(d.record->event.kind, AlertEventKind::kEscalated);
  EXPECT_EQ(d.record->event.at, SimTime{-5});
  EXPECT_EQ(d.record->event.by, "operator_neglect");
  EXPECT_EQ(d.record->event.note, "a \"note\"");
}

TEST_F(OldJournal, ARecordReencodedNowDecodesToTheSameValues) {
  std::ifstream in(path_);
  for (std::string l; std::getline(in, l);) {
    const DecodedRecord old = decode_record(l);
    ASSERT_TRUE(old.record) << old.error;
    const std::string again = encode_record(*old.record);
    const DecodedRecord now = decode_record(std::string_view(again).substr(0, again.size() - 1));
    ASSERT_TRUE(now.record) << now.error;
    const Alert &x = old.record->event.alert, &y = now.record->event.alert;
    EXPECT_EQ(now.record->seq, old.record->seq);
    EXPECT_EQ(now.record->event.note, old.record->event.note);
    EXPECT_EQ(y.id, x.id);
    EXPECT_EQ(y.message, x.message);
    EXPECT_EQ(y.raised_at, x.raised_at);
    EXPECT_EQ(y.acknowledged_at, x.acknowledged_at);
    ASSERT_EQ(y.evidence.size(), x.evidence.size());
    for (std::size_t i = 0; i < x.evidence.size(); ++i) {
      if (std::isnan(x.evidence[i].value))
        EXPECT_TRUE(std::isnan(y.evidence[i].value)) << i;
      else
        EXPECT_EQ(y.evidence[i].value, x.evidence[i].value) << i;
    }
    EXPECT_EQ(y.escalated_by, x.escalated_by);
  }
}

TEST(JournalEncoding, TextThatIsNotUtf8IsWrittenAsReplacementCharactersNeverAFailedWrite) {
  Alert a;
  a.id = 1;
  a.robot_id = "robot_\xff";
  a.message = "cut \xe2\x82";
  const std::string line = encode_record({1, {AlertEventKind::kRaised, SimTime{1}, "auto", "", a}});
  const DecodedRecord d = decode_record(std::string_view(line).substr(0, line.size() - 1));
  ASSERT_TRUE(d.record) << d.error;
  EXPECT_EQ(d.record->event.alert.robot_id, "robot_\xef\xbf\xbd");
  EXPECT_EQ(d.record->event.alert.message.rfind("cut ", 0), 0u);
}

}  // namespace
}  // namespace usar::intervention
