// The soak tool end to end, short (issue 21, item 6): 3 robots for 40 s under its scripted
// operator. It runs to its verdict, its samples parse, every service was sampled throughout,
// the journals (compacted past 4 KiB here, so they must be) stayed under their bound, and every
// operator command was answered exactly once. The 50-robot, 30-min run is `./usar soak`.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "tests/soak/soak_report.h"
#include "tests/support/process.h"

namespace usar {
namespace {

using namespace std::chrono_literals;

TEST(SoakShort, ThreeRobotsFortySecondsTheToolRunsItsSamplesParseAndTheJournalsStayBounded) {
  const std::string out = testing::state_dir() + "/soak";
  testing::Process soak("soak_short", "usar_soak",
                        {"--robots", "3", "--minutes", "0.67", "--sample", "2", "--warmup-minutes", "0.25", "--period",
                         "0.2", "--journal-kib", "4", "--domain", std::to_string(testing::test_domain()), "--out", out});
  const int rc = soak.wait(170s);
  const std::string log = soak.output();
  ASSERT_TRUE(rc == 0 || rc == 1) << "exit " << rc << "\n" << log;  // 1: a verdict of FAIL (printed), not a crash
  EXPECT_NE(log.find(rc == 0 ? "SOAK PASS" : "SOAK FAIL"), std::string::npos) << log;
  EXPECT_NE(log.find("| process | pids | RSS at warm-up (MiB)"), std::string::npos) << log;

  std::ifstream csv(out + "/samples.csv");
  ASSERT_TRUE(csv) << out << "/samples.csv";
  const auto samples = soak::read_samples(csv, out + "/samples.csv");
  std::map<std::string, std::set<double>> rss_times;
  for (const auto& s : samples)
    if (s.kind == "rss_kib") {
      rss_times[s.name].insert(s.t_s);
      EXPECT_GT(s.value, 1024u) << s.name << " at " << s.t_s << " s: an RSS below 1 MiB is not a service's";
    }
  for (const char* name : {"launch", "sim", "robot_1", "robot_2", "robot_3", "intervention", "hmi"})
    EXPECT_GE(rss_times[name].size(), 15u) << name << " sampled " << rss_times[name].size() << " times in 40 s every 2 s";

  soak::Limits limits;
  limits.warmup_s = 15;
  limits.journal_threshold = {{"alerts", 4096}, {"bridge", 4096}};
  const soak::Report r = soak::summarise(samples, limits);
  ASSERT_EQ(r.journals.size(), 2u);
  // Under the services' own bound: max(threshold, 2 x what a compaction kept) + one batch.
  for (const auto& j : r.journals) {
    EXPECT_GT(j.max_bytes, 0u) << j.name << " journal never written";
    EXPECT_LE(j.max_bytes, j.bound) << j.name << ": " << j.why << "\n" << soak::format(r, limits);
  }
  // The bridge's journal takes every accepted command's id: past 4 KiB within 40 s at 5 commands/s.
  EXPECT_GT(r.journals[1].compactions, 0u) << "the bridge journal was never compacted";
  EXPECT_NE(log.find("unanswered; accepted but not answered exactly once: 0"), std::string::npos) << log;
  EXPECT_NE(log.find(" refused, 0 unanswered"), std::string::npos) << log;
}

}  // namespace
}  // namespace usar
