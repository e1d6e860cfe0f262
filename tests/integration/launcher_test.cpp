// The launcher: starts a profile's services, stops them cleanly, and names the
// culprit when one dies.
#include <gtest/gtest.h>
#include <signal.h>

#include <dirent.h>

#include <fstream>
#include <sstream>

#include "tests/support/process.h"

namespace usar {
namespace {

using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

// The launcher's output is its interface (docs/architecture.md, "Processes and the launcher"):
// it is a terminal program, and what it prints (the services' prefixed lines, the culprit's
// name, "all services stopped cleanly") is what its user reads; the exit code says the rest.
bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// The pid of a process whose command line contains every one of `parts`, or -1.
pid_t find_process(const std::vector<std::string>& parts) {
  DIR* d = opendir("/proc");
  pid_t found = -1;
  while (dirent* e = readdir(d)) {
    const pid_t pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    std::ifstream f(std::string("/proc/") + e->d_name + "/cmdline");
    std::stringstream ss;
    ss << f.rdbuf();
    std::string cmd = ss.str();
    for (auto& c : cmd)
      if (c == '\0') c = ' ';
    bool all = true;
    for (const auto& p : parts) all = all && contains(cmd, p);
    if (all) found = pid;
  }
  closedir(d);
  return found;
}

const std::string kDomain = "dds.domain=" + std::to_string(testing::test_domain());

std::vector<std::string> args(std::vector<std::string> a) {
  for (const auto& o : testing::port_overrides()) a.push_back(o);
  return a;
}

TEST(Launcher, RunsTheDefaultProfileForADurationAndStopsCleanly) {
  Process launch("launch_duration", "usar_launch", args({"default", "--duration", "8"}));
  const int rc = launch.wait(60s);
  const std::string out = launch.output();
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(contains(out, "operator console: http://127.0.0.1:" + std::to_string(testing::test_http_port()) + "/"))
      << out;
  for (const char* name : {"sim ", "robot_1 ", "robot_2 ", "robot_3 ", "intervention", "hmi "})
    EXPECT_TRUE(contains(out, name)) << "no output prefixed " << name << "\n" << out;
  EXPECT_TRUE(contains(out, "status      | robot_1")) << "no live status line for robot_1\n" << out;
  EXPECT_TRUE(contains(out, "all services stopped cleanly")) << out;
}

TEST(Launcher, SigtermStopsEveryServiceCleanly) {
  Process launch("launch_sigterm", "usar_launch", args({"default"}));
  ASSERT_TRUE(wait_until([&] { return contains(launch.output(), "status      | robot_3"); }, 30s)) << launch.output();
  launch.signal(SIGTERM);
  EXPECT_EQ(launch.wait(30s), 0) << launch.output();
  EXPECT_TRUE(contains(launch.output(), "all services stopped cleanly")) << launch.output();
  EXPECT_EQ(find_process({"usar_sim", kDomain}), -1) << "the sim outlived the launcher";
}

TEST(Launcher, NamesTheServiceThatDiedAndExitsNonZero) {
  Process launch("launch_crash", "usar_launch", args({"default"}));
  pid_t victim = -1;
  ASSERT_TRUE(wait_until([&] { return (victim = find_process({"usar_controller", "robot_2", kDomain})) > 0; }, 30s))
      << launch.output();
  // Every service is up and robot_2's controller runs: the bridge's live status line for it.
  ASSERT_TRUE(wait_until([&] { return contains(launch.output(), "status      | robot_2"); }, 30s)) << launch.output();
  kill(victim, SIGKILL);
  const int rc = launch.wait(30s);
  const std::string out = launch.output();
  EXPECT_EQ(rc, 3) << out;
  EXPECT_TRUE(contains(out, "robot_2 killed by signal 9")) << out;
  EXPECT_TRUE(contains(out, "stopping the other services because robot_2 died")) << out;
  EXPECT_EQ(find_process({"usar_sim", kDomain}), -1) << "the sim outlived the launcher";
}

TEST(Launcher, RefusesAnInvalidProfileBeforeStartingAnything) {
  Process launch("launch_invalid", "usar_launch", args({"default", "--set", "world.robots=0"}));
  EXPECT_EQ(launch.wait(30s), 2);
  EXPECT_TRUE(contains(launch.output(), "world.robots: 0 is out of range (allowed: 1 .. 10000)")) << launch.output();
  EXPECT_EQ(find_process({"usar_sim", kDomain}), -1);
}

}  // namespace
}  // namespace usar
