// The bench support library on known data: percentiles, the same-run ratio, the memory guard's
// decision at its boundary, the result table and line, /proc parsing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/support/memory_guard.h"
#include "bench/support/proc.h"
#include "bench/support/report.h"
#include "bench/support/stats.h"

namespace usar::bench {
namespace {

std::vector<double> one_to(int n) {  // 1..n, shuffled
  std::vector<double> v;
  for (int i = n; i >= 1; --i) v.push_back(i);
  std::rotate(v.begin(), v.begin() + n / 3, v.end());
  return v;
}

TEST(Percentile, NearestRankOnKnownData) {
  const auto v = one_to(101);  // index round(p * 100): the value is 1 + that
  EXPECT_EQ(percentile(v, 0.0), 1);
  EXPECT_EQ(percentile(v, 0.5), 51);
  EXPECT_EQ(percentile(v, 0.99), 100);
  EXPECT_EQ(percentile(v, 1.0), 101);
  const auto w = one_to(10);  // round(0.5 * 9) = 5 (4.5 rounds up), round(0.99 * 9) = 9
  EXPECT_EQ(percentile(w, 0.5), 6);
  EXPECT_EQ(percentile(w, 0.99), 10);
  EXPECT_EQ(percentile({7.5}, 0.99), 7.5);
  EXPECT_EQ(percentile({}, 0.5), 0);
  EXPECT_EQ(percentile(w, 2.0), 10);  // out of range: clamped, never past the end
  EXPECT_EQ(percentile(w, -1.0), 1);
}

TEST(Summary, EqualsThePercentilesAndTheMax) {
  const auto v = one_to(1000);
  const Summary s = summarize(v);
  EXPECT_EQ(s.n, 1000u);
  EXPECT_EQ(s.p50, percentile(v, 0.5));
  EXPECT_EQ(s.p99, percentile(v, 0.99));
  EXPECT_EQ(s.p99, 990);  // round(0.99 * 999) = 989 -> 990
  EXPECT_EQ(s.max, 1000);
  const Summary none = summarize({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_EQ(none.max, 0);
  EXPECT_EQ(summarize(scaled({1000, 2000, 3000}, 1e-3)).p50, 2.0);
}

TEST(Ratio, ToASameRunBaseline) {
  EXPECT_DOUBLE_EQ(ratio(3.0, 2.0), 1.5);
  EXPECT_DOUBLE_EQ(ratio(1.0, 4.0), 0.25);
  EXPECT_EQ(ratio(3.0, 0.0), 0.0);  // no baseline: 0, not inf
  EXPECT_EQ(ratio(3.0, -1.0), 0.0);
}

TEST(MemoryGuard, RefusesAboveTheShareOfMemAvailableAndOnlyThere) {
  const std::uint64_t available = 1000ull << 20;  // 1000 MiB: 80 % is 800 MiB
  const std::uint64_t share = available * kMemoryPercent / 100;
  EXPECT_TRUE(memory_refusal("run", share, "model", available, "advice").empty());  // control: exactly the share
  EXPECT_TRUE(memory_refusal("run", 1, "model", available, "advice").empty());
  const std::string why = memory_refusal("7 robots", share + 1, "1 MiB each", available, "use fewer robots");
  ASSERT_FALSE(why.empty());
  for (const char* part : {"7 robots", "800 MiB", "1 MiB each", "80 %", "1000 MiB", "MemAvailable", "use fewer robots"})
    EXPECT_NE(why.find(part), std::string::npos) << part << " not in: " << why;
  EXPECT_TRUE(memory_refusal("run", available, "m", available, "a", 100).empty());  // the whole of it, if asked
  EXPECT_FALSE(memory_refusal("run", available + 1, "m", available, "a", 100).empty());
  EXPECT_FALSE(memory_refusal("run", 1, "m", 0, "a").empty());  // nothing available (or /proc unreadable)
}

TEST(MemoryGuard, TheEstimateAddsRobotsProcessesAndTheRest) {
  EXPECT_EQ(expected_rss(0, 0, 5), 5u);
  EXPECT_EQ(expected_rss(10, 2, 5), 5 + 2 * kRssPerControllerProcess + 10 * kRssPerRobot);
  EXPECT_EQ(expected_rss(1000, 20, 200ull << 20), (200ull + 20 * 60 + 1000 * 3) << 20);  // loop, 1,000 robots
}

TEST(ResultTable, RowsRatiosAndDifferencesInTheJson) {
  ResultTable dut_("round trip", "ms");
  dut_.add("system", "system", summarize({2, 4, 6})).add("raw", "raw", summarize({1, 2, 3}), "(a note)");
  dut_.add_ratio("ratio", "system / raw", "system", "raw").add_difference("added", "system - raw", "system", "raw");
  const auto j = dut_.json();
  EXPECT_EQ(j["unit"], "ms");
  EXPECT_EQ(j["rows"]["system"]["n"], 3);
  EXPECT_EQ(j["rows"]["system"]["p50"], 4.0);
  EXPECT_EQ(j["rows"]["raw"]["max"], 3.0);
  EXPECT_DOUBLE_EQ(j["ratios"]["ratio"]["p50"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["ratios"]["ratio"]["p99"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["differences"]["added"]["p50"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["differences"]["added"]["p99"].get<double>(), 3.0);
  EXPECT_THROW(dut_.add_ratio("x", "x", "system", "missing"), std::out_of_range);
  EXPECT_EQ(dut_.row("raw").p99, 3.0);
}

TEST(ResultTable, PrintsOneLinePerRowAndTheResultLineParses) {
  ResultTable dut_("latency", "us");
  dut_.add("a", "first row", summarize({1.5})).add("b", "second row", summarize({3.0})).add_ratio("r", "a / b", "a", "b");
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  dut_.print(f);
  print_result_line("demo", {{"table", dut_.json()}, {"robots", 3}}, f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  std::fclose(f);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);  // header, 2 rows, the ratio, the result line
  EXPECT_NE(text.find("latency (us)"), std::string::npos) << text;
  EXPECT_NE(text.find("0.50x"), std::string::npos) << text;
  const auto at = text.find("demo-result: ");
  ASSERT_NE(at, std::string::npos) << text;
  const auto j = nlohmann::json::parse(text.substr(at + 13));
  EXPECT_EQ(j["robots"], 3);
  EXPECT_EQ(j["table"]["rows"]["b"]["p50"], 3.0);
}

TEST(ProcStats, ParsesStatWithSpacesAndParenthesesInTheName) {
  const auto s = parse_stat("4242 (my (odd) name) S 17 4242 4242 0 -1 4194560 100 0 0 0 250 50 0 0 20 0 9 0 1 2 3");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->comm, "my (odd) name");
  EXPECT_EQ(s->ppid, 17);
  EXPECT_EQ(s->cpu_ticks, 300u);
  EXPECT_FALSE(parse_stat("garbage"));
  EXPECT_FALSE(parse_stat("1 (short) S 2"));
}

TEST(ProcStats, ParsesMemoryFields) {
  const auto m = parse_status_memory("Name:\tx\nVmHWM:\t  2048 kB\nVmRSS:\t  1024 kB\n");
  EXPECT_EQ(m.rss, 1024u * 1024);
  EXPECT_EQ(m.hwm, 2048u * 1024);
  EXPECT_EQ(parse_status_memory("Name:\tkernel thread\n").rss, 0u);
  EXPECT_EQ(parse_mem_available("MemTotal: 100 kB\nMemFree: 5 kB\nMemAvailable: 40 kB\n"), 40u * 1024);
  EXPECT_EQ(parse_mem_available("MemAvailable: 7 kB\n"), 7u * 1024);
}

TEST(ProcStats, ReadsThisProcess) {
  const auto s = parse_stat(read_text("/proc/self/stat"));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ppid, getppid());
  EXPECT_GT(parse_status_memory(read_text("/proc/self/status")).hwm, 0u);
  EXPECT_FALSE(threads_of(getpid()).empty());
  EXPECT_FALSE(cmdline_of(getpid()).empty());
  const auto siblings = children_of(getppid());
  EXPECT_NE(std::find(siblings.begin(), siblings.end(), getpid()), siblings.end());
  volatile double x = 0;  // burn a little CPU so the count is above 0
  for (int i = 0; i < 20000000 && cpu_seconds(getpid()) == 0; ++i) x = x + 1;
  EXPECT_GT(cpu_seconds(getpid()), 0.0);
  EXPECT_EQ(cpu_seconds(-1), 0.0);  // no such process
  EXPECT_GT(mem_available(), 0u);
  const std::string load = load_average();
  EXPECT_EQ(std::count(load.begin(), load.end(), ' '), 2) << load;
}

}  // namespace
}  // namespace usar::bench

// A read that fails after the open (a process exiting while its /proc file is read: ESRCH; here a
// folder: EISDIR) made libstdc++ throw "basic_filebuf::underflow error reading the file", which
// ended a launcher test while it listed processes. It reads as "" instead.
TEST(ReadText, AReadThatFailsAfterTheOpenIsEmptyNotAnException) {
  EXPECT_EQ(usar::bench::read_text("/"), "");
  EXPECT_EQ(usar::bench::read_text("/nonexistent/usar"), "");
  EXPECT_NE(usar::bench::read_text("/proc/self/stat"), "");
}
