// A stop that reaches a service before it has installed its signal handlers (issue 21, found by
// the fault injection: docs/reliability.md): the launcher starts every service with SIGTERM and
// SIGINT blocked and node::install_signal_handlers() unblocks them, so the stop waits for the
// handlers and the service stops cleanly. The probe is a service's start-up (launcher/tests/signal_probe.cpp).
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "bench/support/service.h"
#include "common/process/child_process.h"
#include "launcher/supervisor.h"
#include "tests/support/process.h"

namespace usar {
namespace {

using namespace std::chrono_literals;

const std::string kBinDir = USAR_PROBE_DIR;

launch::ProcessSpec probe(int startup_ms) {
  return {"probe", "launcher_signal_probe", {"--startup-ms", std::to_string(startup_ms)}};
}

TEST(StopSignals, AServiceStoppedAtOnceAfterItsSpawnStopsCleanlyEveryTime) {
  // The window is exec -> install_signal_handlers(): the loader and main() (startup 0) or a
  // start-up that takes a while (every 5th run: 150 ms, as a profile load does).
  for (int i = 0; i < 60; ++i) {
    launch::Supervisor dut(kBinDir, 20.0, false);
    dut.set_line_sink([](const std::string&, std::string_view) {});
    dut.start(probe(i % 5 == 4 ? 150 : 0));
    const auto bad = dut.stop_all();  // SIGTERM at once after the spawn
    ASSERT_TRUE(bad.empty()) << "run " << i << ": " << bad.front().name << " " << bad.front().how;
  }
}

TEST(StopSignals, AStopAfterTheHandlersAreInstalledIsHandledAsBefore) {
  bool ready = false;
  process::ChildOptions o;
  o.argv = {kBinDir + "/launcher_signal_probe"};
  o.block_stop_signals = true;
  o.output = process::OutputMode::kLines;
  o.on_line = [&](std::string_view line) { ready = ready || line == "ready"; };
  process::ChildProcess dut(o);
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!ready && dut.running() && std::chrono::steady_clock::now() < deadline) process::wait_any({&dut}, 100ms);
  ASSERT_TRUE(ready);
  const process::StopResult r = dut.stop(20s);
  EXPECT_FALSE(r.killed);
  EXPECT_TRUE(r.status.clean()) << r.status.describe();
}

// The other spawners of services start them the same way: a test's Process and a bench's
// service (bench::service_options). The probe takes a while before its handlers (150 ms).
TEST(StopSignals, ATestsProcessStoppedAtOnceAfterItsStartStopsCleanly) {
  for (int i = 0; i < 5; ++i) {
    testing::Process dut("stop_signals_probe", kBinDir + "/launcher_signal_probe", {"--startup-ms", "150"});
    ASSERT_EQ(dut.stop(20s), 0) << "run " << i << ": " << dut.output();
  }
}

TEST(StopSignals, ABenchsServiceStoppedAtOnceAfterItsStartStopsCleanly) {
  for (int i = 0; i < 5; ++i) {
    const bench::Service probe{"launcher_signal_probe", {"--startup-ms", "150"}, {}, ""};
    process::ChildProcess dut(bench::service_options(probe, kBinDir));
    const process::StopResult r = dut.stop(20s);
    EXPECT_FALSE(r.killed);
    ASSERT_TRUE(r.status.clean()) << "run " << i << ": " << r.status.describe();
  }
}

// The control: started without the block, the same early stop kills the service by its signal.
TEST(StopSignals, WithoutTheBlockAStopBeforeTheHandlersKillsTheService) {
  process::ChildOptions o;
  o.argv = {kBinDir + "/launcher_signal_probe", "--startup-ms", "3000"};
  o.output = process::OutputMode::kLines;
  o.on_line = [](std::string_view) {};
  process::ChildProcess dut(o);
  const process::StopResult r = dut.stop(20s);
  EXPECT_FALSE(r.killed);
  EXPECT_FALSE(r.status.exited) << r.status.describe();
  EXPECT_EQ(r.status.signal, SIGTERM);
}

// A service that does not exit within its stop grace (stop 26: an intervention service printed
// "stopped" and hung): before the kill the launcher logs, as that service's lines, what each of
// its threads waits in (/proc) and, with gdb on PATH, every thread's backtrace, which names where
// it hangs. Without the dump there is no such line (the kill alone said nothing of why).
TEST(StopSignals, AServiceThatDoesNotExitAtItsStopHasItsThreadsLoggedBeforeTheKill) {
  launch::Supervisor dut(kBinDir, 1.0, false);
  std::mutex m;
  std::vector<std::string> lines;
  dut.set_line_sink([&](const std::string& name, std::string_view line) {
    std::lock_guard<std::mutex> l(m);
    lines.push_back(name + "| " + std::string(line));
  });
  const auto has = [&](const std::string& what) {
    std::lock_guard<std::mutex> l(m);
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& s) { return s.find(what) != std::string::npos; });
  };
  dut.start({"probe", "launcher_signal_probe", {"--hang-at-stop"}});
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!has("probe| ready") && std::chrono::steady_clock::now() < deadline) dut.poll(100ms);
  ASSERT_TRUE(has("probe| ready"));
  const auto bad = dut.stop_all();
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad.front().how.find("was killed"), std::string::npos) << bad.front().how;
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  EXPECT_TRUE(has("probe| did not exit within 1 s of its stop; its threads before the kill:")) << all;
  EXPECT_TRUE(has("probe|   thread ")) << all;  // /proc: one line per thread
  if (std::system("command -v gdb >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(has("probe_hangs_at_its_stop")) << all;  // gdb: the hanging thread's backtrace
  }
}

}  // namespace
}  // namespace usar
