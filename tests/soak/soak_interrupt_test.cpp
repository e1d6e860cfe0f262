// Ctrl-C stops a soak cleanly (issue 21, item 6): SIGINT to usar_soak while it measures stops the
// launcher and every service it started, prints the report of what was sampled, and exits 130.
// Before, usar_soak died at once and left the launcher (its own process group, which the
// terminal's SIGINT does not reach) and the whole fleet running: this test, run against that
// build, failed on each of those checks.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/proc_table.h"
#include "tests/support/process.h"

namespace usar {
namespace {

using namespace std::chrono_literals;

bool gone(long pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// The soak's launcher: its child running usar_launch (0 if none).
long launcher_of(long soak_pid) {
  for (const auto& e : testing::list_processes())
    if (e.ppid == soak_pid && e.cmdline.find("usar_launch") != std::string::npos) return e.pid;
  return 0;
}

TEST(SoakInterrupt, SigintWhileMeasuringStopsTheLauncherAndEveryServiceAndReportsWhatWasSampled) {
  const std::string out = testing::state_dir() + "/soak";
  testing::Process soak("soak_interrupt", "usar_soak",
                        {"--robots", "2", "--minutes", "10", "--sample", "1", "--warmup-minutes", "0.1", "--period",
                         "0.5", "--domain", std::to_string(testing::test_domain()), "--out", out});
  // Measuring, and several samples taken (each round is a few lines per process).
  auto csv_lines = [&] {
    std::ifstream in(out + "/samples.csv");
    return std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
  };
  ASSERT_TRUE(testing::wait_until([&] { return launcher_of(soak.pid()) > 0 && csv_lines() > 100; }, 150s))
      << soak.output();
  const long launcher = launcher_of(soak.pid());
  std::vector<long> services;
  for (const auto& e : testing::list_processes())
    if (e.ppid == launcher) services.push_back(e.pid);
  ASSERT_GE(services.size(), 4u) << "sim, controller(s), intervention, bridge under launcher " << launcher;

  soak.signal(SIGINT);
  const int rc = soak.wait(90s);
  const std::string log = soak.output();
  EXPECT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("soak: interrupted at "), std::string::npos) << log;
  EXPECT_NE(log.find("| process | pids | RSS at warm-up (MiB)"), std::string::npos) << "the table of what was sampled\n"
                                                                                    << log;
  EXPECT_NE(log.find("SOAK INTERRUPTED"), std::string::npos) << log;
  EXPECT_EQ(log.find("SOAK PASS"), std::string::npos) << "an interrupted run is not a pass\n" << log;
  EXPECT_TRUE(std::filesystem::exists(out + "/report.md"));
  EXPECT_TRUE(gone(launcher)) << "launcher " << launcher << " still running after the soak exited";
  for (long pid : services) EXPECT_TRUE(gone(pid)) << "service " << pid << " still running after the soak exited";
  // Leave no fleet behind a failure (the launcher and each service have process groups of their own).
  for (long pid : services)
    if (!gone(pid)) ::kill(static_cast<pid_t>(-pid), SIGKILL);
  if (!gone(launcher)) ::kill(static_cast<pid_t>(-launcher), SIGKILL);
}

}  // namespace
}  // namespace usar
