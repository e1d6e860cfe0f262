// The flags every service shares (node::parse_args), and a program adding its own to them.
#include <gtest/gtest.h>

#include <cstdlib>

#include "system/node/node_main.h"

namespace usar::node {
namespace {

Args parse(std::vector<std::string> words) {
  words.insert(words.begin(), "usar_test");
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  return parse_args(static_cast<int>(argv.size()), argv.data(), "usage: usar_test [--profile P]");
}

std::string error_of(const std::vector<std::string>& words) {
  try {
    parse(words);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NodeArgs, DefaultsWithoutFlags) {
  const Args a = parse({});
  EXPECT_EQ(a.profile, "default");
  EXPECT_TRUE(a.overrides.empty());
  EXPECT_TRUE(a.robots.empty());
  EXPECT_EQ(a.duration_s, 0.0);
  EXPECT_TRUE(a.positional.empty());
}

TEST(NodeArgs, EverySharedFlagKeepsItsMeaning) {
  const Args a = parse({"--profile", "lockstep", "--set", "world.robots=4", "--domain", "47", "--set", "x=y",
                        "--robots", "robot_1,,robot_3", "--duration", "2.5", "out.csv"});
  EXPECT_EQ(a.profile, "lockstep");
  EXPECT_EQ(a.overrides, (std::vector<std::string>{"world.robots=4", "dds.domain=47", "x=y"}))
      << "--domain is an override, in command-line order with --set";
  EXPECT_EQ(a.robots, (std::vector<std::string>{"robot_1", "robot_3"}));
  EXPECT_EQ(a.duration_s, 2.5);
  EXPECT_EQ(a.positional, (std::vector<std::string>{"out.csv"}));
}

TEST(NodeArgs, BadFlagsAreNamed) {
  EXPECT_NE(error_of({"--duration", "-1"}).find("--duration: '-1' is not a number of seconds >= 0"), std::string::npos);
  EXPECT_NE(error_of({"--duration", "soon"}).find("--duration: 'soon' is not a number of seconds >= 0"),
            std::string::npos);
  EXPECT_NE(error_of({"--profil", "x"}).find("unknown option '--profil' (allowed: --profile, --set, --domain, "
                                             "--robots, --duration, --help)"),
            std::string::npos)
      << error_of({"--profil", "x"});
  EXPECT_NE(error_of({"--set"}).find("--set needs a value (key=value)\nusage: usar_test"), std::string::npos);
}

TEST(NodeArgs, AProgramAddsItsOwnFlagsToTheSharedOnes) {
  Args a;
  bool quiet = false;
  cli::ArgParser parser("usage: usar_launch PROFILE [--quiet]");
  add_service_flags(parser, a);
  parser.flag("--quiet", "no status", quiet).positionals("PROFILE", "the profile", a.positional, 1, 1);
  ASSERT_TRUE(parser.parse({"--quiet", "default", "--domain", "3"}));
  EXPECT_TRUE(quiet);
  EXPECT_EQ(a.positional, (std::vector<std::string>{"default"}));
  EXPECT_EQ(a.overrides, (std::vector<std::string>{"dds.domain=3"}));
  EXPECT_THROW(parser.parse({"a", "b"}), cli::UsageError);
}

// USAR_HEAP_STATS_S (the heap diagnostic of every service): a value that is not seconds > 0 stops
// the service with exit code 2 before its body runs; a good one runs the body with the reports
// beside it. Control: unset, the body runs.
TEST(NodeRun, AHeapStatsPeriodThatIsNotSecondsStopsTheService) {
  int ran = 0;
  const auto body = [&ran] {
    ++ran;
    return 0;
  };
  setenv("USAR_HEAP_STATS_S", "ten", 1);
  EXPECT_EQ(run("test", body), 2);
  setenv("USAR_HEAP_STATS_S", "0", 1);
  EXPECT_EQ(run("test", body), 2);
  EXPECT_EQ(ran, 0);
  setenv("USAR_HEAP_STATS_S", "0.01", 1);
  EXPECT_EQ(run("test", body), 0);
  unsetenv("USAR_HEAP_STATS_S");
  EXPECT_EQ(run("test", body), 0);
  EXPECT_EQ(ran, 2);
}

}  // namespace
}  // namespace usar::node
