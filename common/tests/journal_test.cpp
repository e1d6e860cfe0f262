// The shared journal (common/journal): framing and sequence numbers, torn and damaged lines,
// atomic compaction, journals of other missions, missions; and kill -9 at random moments
// (a forked writer) never loses an acknowledged record nor leaves a gap in the numbering.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "common/journal/journal.h"
#include "common/journal/mission.h"
#include "tests/support/temp_dir.h"

namespace usar::journal {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The sequence numbers of a replay, in file order.
std::vector<std::uint64_t> seqs(const Replay& r) {
  std::vector<std::uint64_t> out;
  for (const Entry& e : r.entries) out.push_back(e.seq);
  return out;
}

TEST(Journal, RecordsAreNumberedWithoutGapsAfterTheMissionHeader) {
  usar::testing::TempDir dir("usar_common_journal");
  const std::string path = (dir / "a.journal").string();
  {
    Appender a(path, "the test journal", false, 1, false, "m1-abc");
    EXPECT_EQ(a.append(Json{{"v", 1}, {"seq", 0}, {"x", 1}}), 2u) << "the header is record 1";
    EXPECT_EQ(a.append(Json{{"x", 2}}), 3u);
  }
  const Replay r = read(path, "the test journal");
  EXPECT_TRUE(r.problems.empty());
  EXPECT_EQ(r.mission, "m1-abc");
  EXPECT_EQ(seqs(r), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(r.entries[1].record.dump(), R"({"v":1,"seq":2,"x":1})") << "seq set in place, member order kept";
  EXPECT_EQ(r.bytes, slurp(path).size());
}

TEST(Journal, ATornLastLineIsDroppedNotFatalAndTheNextRecordStaysIsolated) {
  usar::testing::TempDir dir("usar_common_journal");
  const std::string path = (dir / "a.journal").string();
  {
    Appender a(path, "the test journal", false, 1, false);
    a.append(Json{{"x", 1}});
  }
  std::ofstream(path, std::ios::app) << "1234abcd {\"seq\":2,\"x\"";  // killed mid-write
  Replay r = read(path, "the test journal");
  ASSERT_TRUE(r.ends_mid_line);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find(":2: truncated record"), std::string::npos) << r.problems[0];
  {
    Appender a(path, "the test journal", false, r.last_seq + 1, r.ends_mid_line);
    EXPECT_EQ(a.append(Json{{"x", 2}}), 2u);
  }
  r = read(path, "the test journal");
  EXPECT_EQ(seqs(r), (std::vector<std::uint64_t>{1, 2}));
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find("checksum mismatch"), std::string::npos) << "the torn line, isolated: " << r.problems[0];
}

TEST(Journal, DamagedLinesAreReportedWithTheirLineAndSkipped) {
  EXPECT_NE(unframe("garbage").error.find("not a journal record"), std::string::npos);
  const std::string no_seq = frame(Json{{"x", 1}});
  EXPECT_NE(unframe(no_seq.substr(0, no_seq.size() - 1)).error.find("'seq'"), std::string::npos);
  std::string line = frame(Json{{"seq", 4}});
  line[line.size() - 3] = '5';
  EXPECT_NE(unframe(line.substr(0, line.size() - 1)).error.find("checksum mismatch"), std::string::npos);
}

TEST(Journal, CompactionIsAtomicContinuesTheNumberingAndKeepsTheOldFileAsGenerationOne) {
  usar::testing::TempDir dir("usar_common_journal");
  const std::string path = (dir / "a.journal").string();
  Appender a(path, "the test journal", true, 1, false, "m2-abc");
  for (int i = 0; i < 10; ++i) a.append(Json{{"x", i}});
  const std::string before = slurp(path);
  a.compact({Json{{"x", 9}}});
  EXPECT_EQ(slurp(path + ".1"), before);
  EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(::getpid())));
  EXPECT_EQ(a.append(Json{{"x", 10}}), 14u) << "11 before, then the header and one record";
  const Replay r = read(path, "the test journal");
  EXPECT_EQ(r.mission, "m2-abc");
  EXPECT_EQ(seqs(r), (std::vector<std::uint64_t>{12, 13, 14}));
  EXPECT_EQ(r.bytes, a.bytes());
  EXPECT_LT(a.bytes(), before.size());
}

TEST(Journal, AJournalOfAnotherMissionIsSetAsideNotDeleted) {
  usar::testing::TempDir dir("usar_common_journal");
  const std::string path = (dir / "a.journal").string();
  { Appender(path, "the test journal", false, 1, false, "m1-abc").append(Json{{"x", 1}}); }
  const std::string content = slurp(path);
  EXPECT_EQ(set_aside(path, std::string("m1-abc")), path + ".m1-abc.old");
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(slurp(path + ".m1-abc.old"), content);
  std::ofstream(path) << "x\n";
  EXPECT_EQ(set_aside(path, std::nullopt), path + ".unknown.old");
}

TEST(Mission, TheSameWorldContinuesAnotherWorldOrNewStartsOneResumeInsists) {
  const std::string w1 = world_identity("file\nname: a"), w2 = world_identity("file\nname: b");
  EXPECT_EQ(w1, world_identity("file\nname: a")) << "stable";
  EXPECT_NE(w1, w2);
  EXPECT_EQ(w1.size(), 16u);
  const Mission first = decide_mission(std::nullopt, w1, MissionStart::kAuto);
  EXPECT_EQ(first.number, 1u);
  EXPECT_EQ(first.id, "m1-" + w1.substr(0, 8));
  EXPECT_EQ(decide_mission(first, w1, MissionStart::kAuto).id, first.id);
  EXPECT_EQ(decide_mission(first, w1, MissionStart::kResume).id, first.id);
  EXPECT_EQ(decide_mission(first, w1, MissionStart::kNew).id, "m2-" + w1.substr(0, 8));
  const Mission other = decide_mission(first, w2, MissionStart::kAuto);
  EXPECT_EQ(other.id, "m2-" + w2.substr(0, 8));
  try {
    decide_mission(first, w2, MissionStart::kResume);
    FAIL() << "resumed a mission of another world";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot resume mission " + first.id), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--new-mission"), std::string::npos) << e.what();
  }
  EXPECT_THROW(decide_mission(std::nullopt, w1, MissionStart::kResume), std::runtime_error);
}

TEST(Mission, TheFolderRemembersItsMission) {
  usar::testing::TempDir dir("usar_common_journal", usar::testing::TempDir::Start::kAbsent);
  const std::string folder = (dir / "run").string();
  EXPECT_FALSE(read_mission(folder));
  const Mission m = open_mission(folder, "00112233445566aa", MissionStart::kAuto);
  ASSERT_TRUE(read_mission(folder));
  EXPECT_EQ(read_mission(folder)->id, m.id);
  EXPECT_EQ(open_mission(folder, "00112233445566aa", MissionStart::kAuto).id, m.id);
  EXPECT_EQ(open_mission(folder, "00112233445566aa", MissionStart::kNew).number, 2u);
  std::ofstream(mission_file(folder)) << "{damaged";
  EXPECT_FALSE(read_mission(folder)) << "a damaged file counts as none";
  EXPECT_EQ(journal_folder("alerts.journal"), ".");
  EXPECT_EQ(journal_folder("/var/lib/usar/alerts.journal"), "/var/lib/usar");
}

// A forked writer appends counter records, fdatasync'ed, and reports each one on a pipe only
// after append() returned (the acknowledgement); every 20 records it compacts to the newest.
// It is killed (SIGKILL) at a random moment, 20 times; after each kill the journal must hold
// every acknowledged count and its numbers must run without a gap, and the next writer goes on.
TEST(Journal, Kill9AtRandomMomentsLosesNothingAcknowledgedAndLeavesNoGap) {
  usar::testing::TempDir dir("usar_common_journal");
  const std::string path = (dir / "k.journal").string();
  std::mt19937 rng(21);
  std::uint64_t acked = 0;  // the highest count acknowledged so far
  for (int kill = 0; kill < 20; ++kill) {
    const Replay before = read(path, "the test journal");
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      std::uint64_t n = 0;
      for (const Entry& e : before.entries)
        if (e.record.contains("n")) n = std::max(n, e.record["n"].get<std::uint64_t>());
      Appender a(path, "the test journal", true, before.last_seq + 1, before.ends_mid_line, "m1-kill");
      for (;;) {
        ++n;
        a.append(Json{{"n", n}});
        if (::write(fds[1], &n, sizeof n) != sizeof n) ::_exit(1);
        if (n % 20 == 0) a.compact({Json{{"n", n}}});
      }
    }
    ::close(fds[1]);
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(2000, 40000)(rng)));
    ::kill(pid, SIGKILL);
    for (std::uint64_t n = 0; ::read(fds[0], &n, sizeof n) == sizeof n;) acked = std::max(acked, n);
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself";
    const Replay r = read(path, "the test journal");
    std::uint64_t newest = 0;
    for (const Entry& e : r.entries)
      if (e.record.contains("n")) newest = std::max(newest, e.record["n"].get<std::uint64_t>());
    EXPECT_GE(newest, acked) << "kill " << kill << ": an acknowledged record is missing";
    const auto s = seqs(r);
    for (std::size_t i = 1; i < s.size(); ++i) ASSERT_EQ(s[i], s[i - 1] + 1) << "kill " << kill << ": a gap";
    for (const auto& p : r.problems) EXPECT_NE(p.find("truncated record"), std::string::npos) << p;
  }
  EXPECT_GT(acked, 20u) << "the writer got going";
}

}  // namespace
}  // namespace usar::journal
