// ChildProcess with real children (/bin/sh): exit codes and signals, output to
// a file or as lines, environment and working directory, start failures, stop
// (SIGTERM, then SIGKILL after the grace) and no orphans. Each test waits for
// the event it checks (an exit, a line), never for a fixed time.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/process/child_process.h"
#include "tests/support/temp_dir.h"

namespace usar::process {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

ChildOptions shell(const std::string& script) {
  ChildOptions o;
  o.argv = {"/bin/sh", "-c", script};
  return o;
}

// A child whose output lines are collected in `lines`.
struct LineChild {
  explicit LineChild(const std::string& script) : dut_(options(script)) {}
  ChildOptions options(const std::string& script) {
    ChildOptions o = shell(script);
    o.output = OutputMode::kLines;
    o.on_line = [this](std::string_view l) { lines.emplace_back(l); };
    return o;
  }
  // Reads output until `n` lines arrived (or 20 s passed, which fails the test).
  bool wait_for_lines(std::size_t n) {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (lines.size() < n && std::chrono::steady_clock::now() < deadline) wait_any({&dut_}, 1s);
    return lines.size() >= n;
  }
  std::vector<std::string> lines;
  ChildProcess dut_;
};

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// True once process `pid` (a grandchild, reparented to this process as the
// subreaper) has exited, waiting at most 20 s; `signal` gets what ended it.
bool exits(pid_t pid, int& signal) {
  const int fd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  if (fd < 0) return errno == ESRCH;
  pollfd p{fd, POLLIN, 0};
  const bool gone = ::poll(&p, 1, 20000) == 1;
  ::close(fd);
  int st = 0;
  if (gone && ::waitpid(pid, &st, 0) == pid && WIFSIGNALED(st)) signal = WTERMSIG(st);
  return gone;
}

class ChildProcessTest : public ::testing::Test {
 protected:
  testing::TempDir dir_{"usar_child_test"};
};

TEST_F(ChildProcessTest, ReportsTheExitCode) {
  ChildProcess dut(shell("exit 3"));
  const auto s = dut.wait(20s);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->exited);
  EXPECT_EQ(s->code, 3);
  EXPECT_FALSE(s->clean());
  EXPECT_EQ(s->shell_code(), 3);
  EXPECT_EQ(s->describe(), "exited with code 3");
  EXPECT_FALSE(dut.running());
  EXPECT_EQ(dut.exit_status()->code, 3);
  EXPECT_EQ(dut.name(), "sh");
}

TEST_F(ChildProcessTest, ReportsTheSignalThatEndedIt) {
  ChildProcess dut(shell("kill -SEGV $$"));
  const auto s = dut.wait(20s);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->exited);
  EXPECT_EQ(s->signal, SIGSEGV);
  EXPECT_EQ(s->shell_code(), 128 + SIGSEGV);
  EXPECT_EQ(s->describe(), "killed by signal 11 (Segmentation fault)");
}

TEST_F(ChildProcessTest, ACleanExitIsClean) {
  ChildOptions o;
  o.argv = {"sh", "-c", "exit 0"};  // a bare name is searched in PATH
  ChildProcess dut(o);
  const auto s = dut.wait(20s);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->clean());
}

TEST_F(ChildProcessTest, LinesReachTheCallbackAndALastPartialLineAtExit) {
  LineChild c("printf 'first\\nsecond\\n'; printf 'third' >&2");
  ASSERT_TRUE(c.dut_.wait(20s));
  EXPECT_EQ(c.lines, (std::vector<std::string>{"first", "second", "third"}));
}

TEST_F(ChildProcessTest, ALineArrivesWhileTheChildRuns) {
  LineChild c("echo ready; exec sleep 1000");
  ASSERT_TRUE(c.wait_for_lines(1));
  EXPECT_EQ(c.lines[0], "ready");
  EXPECT_TRUE(c.dut_.running());
}

TEST_F(ChildProcessTest, WaitAnyWakesForTheChildThatSpoke) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ChildProcess quiet(shell("exec sleep 1000"));
  LineChild talker("read x < '" + fifo.string() + "'; echo got $x; exec sleep 1000");
  std::ofstream(fifo) << "it\n";  // opens once the talker does
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (talker.lines.empty() && std::chrono::steady_clock::now() < deadline) wait_any({&quiet, &talker.dut_}, 1s);
  ASSERT_EQ(talker.lines.size(), 1u);
  EXPECT_EQ(talker.lines[0], "got it");
  EXPECT_TRUE(quiet.running());
}

TEST_F(ChildProcessTest, OutputGoesToAFileWithStderr) {
  ChildOptions o = shell("echo out; echo err >&2");
  o.output = OutputMode::kFile;
  o.output_file = (dir_ / "child.log").string();
  ChildProcess dut(o);
  ASSERT_TRUE(dut.wait(20s));
  EXPECT_EQ(read_file(dir_ / "child.log"), "out\nerr\n");
}

TEST_F(ChildProcessTest, EnvironmentAndWorkingDirectoryAreTheChildsOwn) {
  ChildOptions o = shell("echo \"$USAR_CHILD_TEST $HOME\"; pwd");
  o.env = {"USAR_CHILD_TEST=hello", "HOME=/nowhere"};
  o.working_dir = dir_.path().string();
  o.output = OutputMode::kLines;
  std::vector<std::string> lines;
  o.on_line = [&](std::string_view l) { lines.emplace_back(l); };
  ChildProcess dut(o);
  ASSERT_TRUE(dut.wait(20s));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "hello /nowhere") << "added, and replacing an inherited variable";
  EXPECT_EQ(fs::canonical(lines[1]), fs::canonical(dir_));
  EXPECT_EQ(std::getenv("USAR_CHILD_TEST"), nullptr) << "the parent's environment is untouched";
}

TEST_F(ChildProcessTest, ItRunsInItsOwnProcessGroup) {
  LineChild c("cut -d' ' -f5 /proc/$$/stat");  // the shell's process group
  ASSERT_TRUE(c.dut_.wait(20s));
  ASSERT_FALSE(c.lines.empty());
  EXPECT_EQ(std::stoi(c.lines[0]), c.dut_.pid());
  EXPECT_NE(c.dut_.pid(), ::getpgrp());
}

TEST_F(ChildProcessTest, AProgramThatCannotRunThrowsWithItsName) {
  ChildOptions o;
  o.argv = {"/nonexistent/usar_nothing", "--flag"};
  try {
    ChildProcess dut(o);
    FAIL() << "started a missing program";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot run /nonexistent/usar_nothing: No such file or directory");
  }
}

TEST_F(ChildProcessTest, AMissingWorkingDirectoryOrAnUnwritableLogThrowsWithThePath) {
  ChildOptions o = shell("exit 0");
  o.working_dir = (dir_ / "missing").string();
  try {
    ChildProcess dut(o);
    FAIL() << "started in a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(o.working_dir), std::string::npos) << e.what();
  }
  ChildOptions f = shell("exit 0");
  f.output = OutputMode::kFile;
  f.output_file = (dir_ / "missing" / "x.log").string();
  try {
    ChildProcess dut(f);
    FAIL() << "started with an unwritable log";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f.output_file), std::string::npos) << e.what();
  }
}

TEST_F(ChildProcessTest, WaitReturnsNothingWhileItRuns) {
  LineChild c("echo ready; exec sleep 1000");
  ASSERT_TRUE(c.wait_for_lines(1));
  EXPECT_FALSE(c.dut_.wait(10ms));
  EXPECT_TRUE(c.dut_.running());
}

TEST_F(ChildProcessTest, StopEndsItWithSigtermWithinTheGrace) {
  LineChild c("echo ready; exec sleep 1000");
  ASSERT_TRUE(c.wait_for_lines(1));
  const StopResult r = c.dut_.stop(20s);
  EXPECT_FALSE(r.killed);
  EXPECT_EQ(r.status.signal, SIGTERM);
  EXPECT_FALSE(c.dut_.running());
}

TEST_F(ChildProcessTest, StopContinuesAStoppedChildSoSigtermReachesIt) {
  LineChild c("echo ready; exec sleep 1000");
  ASSERT_TRUE(c.wait_for_lines(1));
  c.dut_.signal(SIGSTOP);
  const StopResult r = c.dut_.stop(20s);
  EXPECT_FALSE(r.killed);
  EXPECT_EQ(r.status.signal, SIGTERM);
}

TEST_F(ChildProcessTest, AChildThatIgnoresSigtermIsKilledAfterTheGrace) {
  LineChild c("trap '' TERM; echo ready; while :; do sleep 1; done");
  ASSERT_TRUE(c.wait_for_lines(1));
  const StopResult r = c.dut_.stop(200ms);
  EXPECT_TRUE(r.killed);
  EXPECT_EQ(r.status.signal, SIGKILL);
  EXPECT_EQ(r.status.describe(), "killed by signal 9 (Killed)");
}

TEST_F(ChildProcessTest, RequestStopThenWaitOrKillSharesOneDeadline) {
  LineChild a("echo ready; exec sleep 1000"), b("echo ready; exec sleep 1000");
  ASSERT_TRUE(a.wait_for_lines(1));
  ASSERT_TRUE(b.wait_for_lines(1));
  a.dut_.request_stop();
  b.dut_.request_stop();
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  EXPECT_EQ(a.dut_.wait_or_kill(deadline).status.signal, SIGTERM);
  EXPECT_EQ(b.dut_.wait_or_kill(deadline).status.signal, SIGTERM);
}

// Orphans: this test process is the subreaper, so a grandchild whose parent
// dies becomes its child and its end can be awaited here.
class NoOrphans : public ChildProcessTest {
 protected:
  void SetUp() override {
    ChildProcessTest::SetUp();
    ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  }
};

TEST_F(NoOrphans, ADestroyedChildTakesItsProcessGroupAlong) {
  pid_t grandchild = -1;
  {
    LineChild c("sleep 1000 & echo $!; wait");
    ASSERT_TRUE(c.wait_for_lines(1));
    grandchild = std::stoi(c.lines[0]);
  }
  int sig = 0;
  EXPECT_TRUE(exits(grandchild, sig)) << "the grandchild outlived its ChildProcess";
  EXPECT_EQ(sig, SIGKILL);
}

TEST_F(NoOrphans, ALeaderThatExitsTakesItsProcessGroupAlong) {
  LineChild c("sleep 1000 & echo $!");
  ASSERT_TRUE(c.wait_for_lines(1));
  const pid_t grandchild = std::stoi(c.lines[0]);
  const auto s = c.dut_.wait(20s);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->clean());
  int sig = 0;
  EXPECT_TRUE(exits(grandchild, sig)) << "the grandchild outlived the reaped leader";
  EXPECT_EQ(sig, SIGKILL);
}

}  // namespace
}  // namespace usar::process
