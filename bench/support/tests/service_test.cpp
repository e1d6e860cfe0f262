// Starting a bench's services (bench/support/service.h): the child options a Service gives
// (program from bin/, arguments, working directory, log), a real child started in a fresh run
// folder, the profile arguments, and the shared flags with their exits (help 0, usage error 2).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bench/support/run.h"
#include "bench/support/service.h"

namespace usar::bench {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(ServiceTest, OptionsRunTheProgramFromBinWithItsArgumentsFolderAndLog) {
  const Service s{"usar_sim", {"--profile", "default"}, "/tmp/run-1", "/tmp/sim.log", std::chrono::milliseconds(30000)};
  const process::ChildOptions o = service_options(s, "/b/bin");
  EXPECT_EQ(o.argv, (std::vector<std::string>{"/b/bin/usar_sim", "--profile", "default"}));
  EXPECT_EQ(o.working_dir, "/tmp/run-1");
  EXPECT_EQ(o.output, process::OutputMode::kFile);
  EXPECT_EQ(o.output_file, "/tmp/sim.log");
  EXPECT_EQ(o.stop_grace, std::chrono::milliseconds(30000));
}

TEST(ServiceTest, WithoutALogItInheritsThisProcesssOutputAPathIsRunAsIsAndNoBinMeansPath) {
  const process::ChildOptions o = service_options({"usar_bridge", {}, {}, ""}, "/b/bin");
  EXPECT_EQ(o.output, process::OutputMode::kInherit);
  EXPECT_EQ(o.working_dir, "");
  EXPECT_EQ(o.stop_grace, std::chrono::milliseconds(5000));
  EXPECT_EQ(service_options({"/opt/x/echo", {}, {}, ""}, "/b/bin").argv.front(), "/opt/x/echo");
  EXPECT_EQ(service_options({"ddsperf", {}, {}, ""}, {}).argv.front(), "ddsperf");
}

// Ours that unblock SIGTERM/SIGINT once their handlers exist start with them blocked (by name or
// path); a program that never unblocks them must not (a stop would wait for SIGKILL).
TEST(ServiceTest, OnlyProgramsThatUnblockTheStopSignalsStartWithThemBlockedAndTheEnvironmentIsPassed) {
  for (const char* p : {"usar_sim", "usar_controller", "usar_intervention", "usar_bridge", "usar_operator",
                        "usar_launch", "/b/bin/usar_soak", "/b/bench/loop"})
    EXPECT_TRUE(service_options({p, {}, {}, ""}, "/b/bin").block_stop_signals) << p;
  for (const char* p : {"cyclone_peer", "fastdds_operator_peer", "usar_record", "usar_replay", "usar_render", "sh",
                        "ddsperf", "/usr/bin/node", "/b/bin/usar_sim_x"})
    EXPECT_FALSE(service_options({p, {}, {}, ""}, "/b/bin").block_stop_signals) << p;
  Service s{"usar_sim", {}, {}, ""};
  s.env = {"USAR_DOMAIN=7"};
  EXPECT_EQ(service_options(s, "/b/bin").env, (std::vector<std::string>{"USAR_DOMAIN=7"}));
}

TEST(ServiceTest, AStartedChildRunsInItsFreshFolderAndLogsThere) {
  const std::filesystem::path dir = fresh_run_dir("usar-service-test");
  ASSERT_TRUE(std::filesystem::is_empty(dir)) << "a fresh run folder starts empty";
  const std::filesystem::path log = dir / "child.log";
  {
    process::ChildProcess child(service_options({"sh", {"-c", "pwd; echo started"}, dir, log.string()}, {}));
    const auto status = child.wait(std::chrono::seconds(30));
    ASSERT_TRUE(status.has_value());
    EXPECT_TRUE(status->clean()) << status->describe();
  }
  EXPECT_EQ(slurp(log), std::filesystem::canonical(dir).string() + "\nstarted\n");
  // Control: another run gets another, empty folder.
  const std::filesystem::path other = fresh_run_dir("usar-service-test");
  EXPECT_NE(other, dir);
  EXPECT_TRUE(std::filesystem::is_empty(other));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(other);
}

TEST(ServiceTest, ProfileArgsNameTheProfileTheDomainAndEachOverride) {
  EXPECT_EQ(profile_args("default", 141, {"hmi.http.enabled=false", "world.robots=3"}),
            (std::vector<std::string>{"--profile", "default", "--set", "dds.domain=141", "--set",
                                      "hmi.http.enabled=false", "--set", "world.robots=3"}));
  EXPECT_EQ(profile_args("trials", 7), (std::vector<std::string>{"--profile", "trials", "--set", "dds.domain=7"}));
}

struct Parsed {
  ServiceFlags flags;
  int robots = 1;
  std::optional<int> exit_code;
};

Parsed parse(std::vector<std::string> args) {
  Parsed p;
  cli::ArgParser parser("usage: x [--robots N] [--domain D] [--set key=value ...]", "a bench");
  parser.option("--robots", "N", "robots", p.robots);
  add_service_flags(parser, p.flags, 83, "a profile override");
  args.insert(args.begin(), "x");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  p.exit_code = parse_or_exit(parser, static_cast<int>(argv.size()), argv.data(), [&] {
    if (p.robots < 1) throw cli::UsageError("--robots must be >= 1");
  });
  return p;
}

TEST(ServiceFlagsTest, DomainAndRepeatedSetsAreRead) {
  const Parsed p = parse({"--domain", "141", "--set", "a=1", "--robots", "2", "--set", "b=2"});
  EXPECT_FALSE(p.exit_code.has_value());
  EXPECT_EQ(p.flags.resolved_domain(83), 141);
  EXPECT_EQ(p.flags.sets, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_EQ(p.robots, 2);
}

TEST(ServiceFlagsTest, WithoutDomainUsarDomainElseTheBenchsDefault) {
  const char* saved = std::getenv("USAR_DOMAIN");
  const std::string keep = saved ? saved : "";
  const Parsed p = parse({});
  ASSERT_FALSE(p.exit_code.has_value());
  setenv("USAR_DOMAIN", "150", 1);
  EXPECT_EQ(p.flags.resolved_domain(83), 150);
  unsetenv("USAR_DOMAIN");
  EXPECT_EQ(p.flags.resolved_domain(83), 83);
  // Set but not a domain: refused by name, never read as domain 0 (a running system's).
  for (const char* bad : {"abc", "12x", "233", "-1", " 7"}) {
    setenv("USAR_DOMAIN", bad, 1);
    try {
      (void)p.flags.resolved_domain(83);
      ADD_FAILURE() << "USAR_DOMAIN='" << bad << "' was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), std::string("USAR_DOMAIN: '") + bad + "' is not a DDS domain (allowed: 0 .. 232)");
    }
  }
  unsetenv("USAR_DOMAIN");
  if (saved) setenv("USAR_DOMAIN", keep.c_str(), 1);
}

TEST(ServiceFlagsTest, HelpExitsZeroAUsageErrorOrAFailedCheckExitsTwo) {
  EXPECT_EQ(parse({"--help"}).exit_code, 0);
  EXPECT_EQ(parse({"--domain", "x"}).exit_code, 2);
  EXPECT_EQ(parse({"--nope"}).exit_code, 2);
  EXPECT_EQ(parse({"--robots", "0"}).exit_code, 2) << "the bench's own check";
  EXPECT_FALSE(parse({"--robots", "1"}).exit_code.has_value()) << "control: the same flag in range";
}

}  // namespace
}  // namespace usar::bench
