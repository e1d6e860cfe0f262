#include "common/lockstep/tick_digest.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace usar::lockstep {
namespace {

DigestLine line(Tick t, const std::string& process, const std::string& input, std::uint64_t d,
                const std::string& detail = "") {
  return DigestLine{t, process, input, d, detail};
}

TEST(Digest, SameValuesSameDigestAndAnyBitChangesIt) {
  const auto a = Digest().add(1.5).add("robot_1").add(std::uint64_t{7}).value();
  EXPECT_EQ(a, Digest().add(1.5).add("robot_1").add(std::uint64_t{7}).value());
  EXPECT_NE(a, Digest().add(1.5000000000000002).add("robot_1").add(std::uint64_t{7}).value());
  // Strings are length-prefixed: "ab"+"c" is not "a"+"bc".
  EXPECT_NE(Digest().add("ab").add("c").value(), Digest().add("a").add("bc").value());
}

TEST(FirstDivergence, IdenticalRunsAgree) {
  const std::vector<DigestLine> a{line(5, "operator", "view.robots", 1), line(5, "runner", "truth:robot_1", 2),
                                  line(10, "operator", "commands", 3)};
  EXPECT_FALSE(first_divergence(a, a).has_value());
}

TEST(FirstDivergence, NamesTheFirstTickProcessAndInput) {
  const std::vector<DigestLine> a{line(5, "operator", "view.online", 1, "robot_1 robot_2"),
                                  line(10, "operator", "commands", 3), line(10, "runner", "truth:robot_1", 4),
                                  line(15, "operator", "commands", 9)};
  std::vector<DigestLine> b = a;
  b[1].digest = 30;  // tick 10 differs in two inputs
  b[2].digest = 40;
  b[3].digest = 90;  // and later
  const auto d = first_divergence(a, b);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->tick, 10u);
  EXPECT_EQ(d->process, "operator");
  EXPECT_EQ(d->input, "commands");
  EXPECT_EQ(d->others_at_tick, 1);
  EXPECT_NE(describe(*d, 0.1).find("tick 10 (1 s): operator commands"), std::string::npos) << describe(*d, 0.1);
}

TEST(FirstDivergence, RecordsOfOneKeyAreASetNotASequence) {
  const std::vector<DigestLine> a{line(4, "runner", "registry", 1), line(4, "runner", "registry", 2)};
  const std::vector<DigestLine> b{line(4, "runner", "registry", 2), line(4, "runner", "registry", 1)};
  EXPECT_FALSE(first_divergence(a, b).has_value()) << "arrival order alone is not a difference";
  const std::vector<DigestLine> c{line(4, "runner", "registry", 2)};  // control: one version lost
  ASSERT_TRUE(first_divergence(a, c).has_value());
}

TEST(FirstDivergence, AMissingRecordDiffersButARunThatEndedEarlierDoesNot) {
  const std::vector<DigestLine> a{line(5, "operator", "commands", 1), line(10, "operator", "commands", 2),
                                  line(15, "operator", "commands", 3)};
  const std::vector<DigestLine> shorter{line(5, "operator", "commands", 1), line(10, "operator", "commands", 2)};
  EXPECT_FALSE(first_divergence(a, shorter).has_value());
  const std::vector<DigestLine> gap{line(5, "operator", "commands", 1), line(15, "operator", "commands", 3)};
  const auto d = first_divergence(a, gap);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->tick, 10u);
  EXPECT_EQ(d->b_detail, "(none)");
}

TEST(DigestLog, WritesLinesThatReadBack) {
  const auto file = std::filesystem::temp_directory_path() / ("tick_digest_test_" + std::to_string(::getpid()));
  {
    DigestLog log(file.string(), "operator");
    log.record(25, "view online", 0xabcdefULL, "robot_1 robot_2\nx");
    log.record(30, "commands", 1);
  }
  std::ifstream in(file);
  const auto lines = read_digest_lines(in);
  std::filesystem::remove(file);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].tick, 25u);
  EXPECT_EQ(lines[0].process, "operator");
  EXPECT_EQ(lines[0].input, "view_online");
  EXPECT_EQ(lines[0].digest, 0xabcdefULL);
  EXPECT_EQ(lines[0].detail, "robot_1 robot_2 x");
  EXPECT_EQ(lines[1].detail, "");
  DigestLog off;
  EXPECT_FALSE(off.on());
  off.record(1, "x", 2);  // a no-op
}

}  // namespace
}  // namespace usar::lockstep
