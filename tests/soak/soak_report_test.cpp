// The soak's verdict rules (tests/soak/soak_report.h) on made-up samples: each rule with the
// case that passes and the case that fails.
#include "tests/soak/soak_report.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

namespace usar::soak {
namespace {

// `name` sampled every 10 s from 0 to 600 s: RSS `base` KiB until `from_s`, then `base * factor`.
void rss(std::vector<Sample>& s, const std::string& name, double base, double factor = 1.0, double from_s = 1e9,
         long pid = 100) {
  for (int t = 0; t <= 600; t += 10)
    s.push_back({double(t), "rss_kib", name, pid, std::uint64_t(t >= from_s ? base * factor : base)});
}

Limits limits() {
  Limits l;
  l.warmup_s = 120;
  l.journal_threshold["bridge"] = 64 * 1024;
  return l;
}

// The bridge journal: grows to `max_bytes`, then `compactions` (if any) leave `kept` bytes.
void journal(std::vector<Sample>& s, std::uint64_t max_bytes, std::uint64_t compactions, std::uint64_t kept = 1000) {
  s.push_back({10, "journal_bytes", "bridge", 0, max_bytes / 2});
  s.push_back({10, "journal_compactions", "bridge", 0, 0});
  s.push_back({20, "journal_bytes", "bridge", 0, max_bytes});
  s.push_back({20, "journal_compactions", "bridge", 0, 0});
  s.push_back({30, "journal_bytes", "bridge", 0, compactions ? kept : max_bytes});
  s.push_back({30, "journal_compactions", "bridge", 0, compactions});
}

const ProcessRow& row(const Report& r, const std::string& name) {
  for (const auto& p : r.processes)
    if (p.name == name) return p;
  throw std::runtime_error("no row " + name);
}

TEST(SoakReport, SamplesRoundTripThroughTheCsvAndABadLineIsNamed) {
  std::stringstream io;
  io << kCsvHeader << to_csv({12.34, "rss_kib", "robot_7", 4242, 51200}) << to_csv({12.3, "journal_bytes", "bridge", 0, 9});
  const auto back = read_samples(io, "samples.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].t_s, 12.3);
  EXPECT_EQ(back[0].kind, "rss_kib");
  EXPECT_EQ(back[0].name, "robot_7");
  EXPECT_EQ(back[0].pid, 4242);
  EXPECT_EQ(back[0].value, 51200u);
  for (const std::string bad : {"1.0,rss_kib,sim,1", "x,rss_kib,sim,1,2", "1.0,heap,sim,1,2", "1.0,rss_kib,sim,1,-2",
                                "1.0,rss_kib,,1,2"}) {
    std::stringstream in(std::string(kCsvHeader) + bad + "\n");
    try {
      read_samples(in, "samples.csv");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("samples.csv:2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  std::stringstream headless("1.0,rss_kib,sim,1,2\n");
  EXPECT_THROW(read_samples(headless, "samples.csv"), std::runtime_error);
}

TEST(SoakReport, RssGrowthIsMeasuredFromTheWarmUpOnAndPast5PercentFails) {
  std::vector<Sample> s;
  rss(s, "sim", 100000, 1.5, 60);         // grows during the warm-up only: flat after it
  rss(s, "robot_1", 100000, 1.04, 300);   // +4 %
  rss(s, "robot_10", 100000, 1.06, 300);  // +6 %
  rss(s, "robot_2", 100000);
  journal(s, 60 * 1024, 2);
  const Report r = summarise(s, limits());
  EXPECT_TRUE(row(r, "sim").pass) << row(r, "sim").why;
  EXPECT_NEAR(row(r, "sim").growth_pct, 0.0, 1e-9);
  EXPECT_TRUE(row(r, "robot_1").pass) << row(r, "robot_1").why;
  EXPECT_NEAR(row(r, "robot_1").growth_pct, 4.0, 1e-6);
  EXPECT_FALSE(row(r, "robot_10").pass);
  EXPECT_NEAR(row(r, "robot_10").growth_pct, 6.0, 1e-6);
  EXPECT_NE(row(r, "robot_10").why.find("RSS grew 6.0 % (allowed: <= 5.0 %)"), std::string::npos) << row(r, "robot_10").why;
  EXPECT_FALSE(r.pass);
  ASSERT_EQ(r.processes.size(), 4u);
  EXPECT_EQ(r.processes[1].name, "robot_2") << "natural order: robot_2 before robot_10";
  EXPECT_EQ(r.processes[2].name, "robot_10");
  EXPECT_NE(format(r, limits()).find("FAIL: 3/4 processes ok, 1/1 journals ok"), std::string::npos) << format(r, limits());
}

TEST(SoakReport, AControllersGrowthIsThatOfItsRssNetOfItsRobotsMaps) {
  // Two controller processes whose maps grow by 30,000 KiB (the robots see more of the arena);
  // robot_1's RSS grows by exactly that, robot_2's by 7,000 KiB more (+7 % of the rest).
  std::vector<Sample> s;
  for (int t = 0; t <= 600; t += 10) {
    const double maps = 10000.0 + 50.0 * t;  // 10,000 KiB at 0 s, 40,000 at 600 s
    s.push_back({double(t), "rss_kib", "robot_1", 100, std::uint64_t(100000 + maps)});
    s.push_back({double(t), "map_kib", "robot_1", 100, std::uint64_t(maps)});
    s.push_back({double(t), "rss_kib", "robot_2", 101, std::uint64_t(100000 + maps + (t >= 300 ? 7000 : 0))});
    s.push_back({double(t), "map_kib", "robot_2", 101, std::uint64_t(maps)});
  }
  rss(s, "sim", 100000);
  journal(s, 60 * 1024, 2);
  const Report r = summarise(s, limits());
  const ProcessRow& one = row(r, "robot_1");
  EXPECT_TRUE(one.pass) << one.why;
  EXPECT_TRUE(one.has_maps);
  EXPECT_NEAR(one.growth_pct, 0.0, 1e-9);
  EXPECT_NEAR(one.map_end_kib - one.map_warm_kib, 50.0 * (590 - 130), 1e-6) << "the maps' growth is shown";
  EXPECT_GT(one.rss_end_kib, one.rss_warm_kib * 1.1) << "the raw RSS is shown as measured";
  const ProcessRow& two = row(r, "robot_2");
  EXPECT_FALSE(two.pass);
  EXPECT_NEAR(two.growth_pct, 7.0, 1e-6);
  EXPECT_NE(two.why.find("RSS net of its robots' maps grew 7.0 %"), std::string::npos) << two.why;
  EXPECT_FALSE(row(r, "sim").has_maps);
  EXPECT_NE(format(r, limits()).find("| - |"), std::string::npos) << "a process without maps shows none";
}

TEST(SoakReport, OnlyDeadlineMissesAfterTheWarmUpCountAndARestartFails) {
  std::vector<Sample> s;
  rss(s, "robot_1", 50000);
  rss(s, "robot_2", 50000);
  rss(s, "robot_3", 50000, 1.0, 1e9, 100);
  s.push_back({400, "rss_kib", "robot_3", 101, 50000});  // a second incarnation
  for (int t = 0; t <= 600; t += 10) {
    s.push_back({double(t), "deadline_misses", "robot_1", 100, std::uint64_t(t < 100 ? t / 10 : 9)});  // start-up only
    s.push_back({double(t), "deadline_misses", "robot_2", 100, std::uint64_t(t < 500 ? 0 : 2)});
  }
  journal(s, 1000, 1);
  const Report r = summarise(s, limits());
  EXPECT_TRUE(row(r, "robot_1").pass) << row(r, "robot_1").why;
  EXPECT_EQ(row(r, "robot_1").misses, 0u);
  EXPECT_FALSE(row(r, "robot_2").pass);
  EXPECT_EQ(row(r, "robot_2").misses, 2u);
  EXPECT_FALSE(row(r, "robot_3").pass);
  EXPECT_EQ(row(r, "robot_3").incarnations, 2);
}

// The bound is max(threshold 64 KiB, 2 x kept) + 16 KiB.
TEST(SoakReport, AJournalPassesOnlyIfCompactedAndNeverPastItsBound) {
  for (const auto& [max, compactions, kept, pass] :
       {std::tuple<std::uint64_t, std::uint64_t, std::uint64_t, bool>{70 * 1024, 3, 1000, true},
        {(64 + 17) * 1024, 3, 1000, false},
        {30 * 1024, 0, 1000, false},
        {150 * 1024, 2, 70 * 1024, true},  // a large kept state: compacted again at 2 x 70 KiB
        {160 * 1024, 2, 70 * 1024, false}}) {
    std::vector<Sample> s;
    rss(s, "hmi", 80000);
    journal(s, max, compactions, kept);
    const Report r = summarise(s, limits());
    ASSERT_EQ(r.journals.size(), 1u);
    EXPECT_EQ(r.journals[0].pass, pass) << max << " bytes, " << compactions << " compactions: " << r.journals[0].why;
    EXPECT_EQ(r.pass, pass);
    EXPECT_EQ(r.journals[0].max_bytes, max);
    EXPECT_EQ(r.journals[0].kept_max, compactions ? kept : 0u);
  }
  std::vector<Sample> s;
  rss(s, "hmi", 80000);
  EXPECT_EQ(summarise(s, limits()).journals[0].why, "never sampled");
}

TEST(SoakReport, AProcessFirstSeenAfterTheWarmUpHasNothingToCompare) {
  std::vector<Sample> s;
  for (int t = 200; t <= 600; t += 10) s.push_back({double(t), "rss_kib", "intervention", 7, 1000});
  journal(s, 1000, 1);
  const Report r = summarise(s, limits());
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(row(r, "intervention").why, "first sampled after the warm-up (started late or restarted)");
}

}  // namespace
}  // namespace usar::soak
