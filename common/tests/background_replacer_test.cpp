// journal::BackgroundReplacer: a control loop hands whole files over and never waits for the
// disk; the newest content wins; flush() waits for everything handed over before it; failures
// are reported once per failing stretch; the destructor writes what is still pending.
#include <gtest/gtest.h>

#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/journal/background_replacer.h"
#include "tests/support/temp_dir.h"

namespace usar::journal {
namespace {

/// A disk the test controls: every write is recorded, and writes block while the gate is shut.
class FakeDisk {
 public:
  BackgroundReplacer::WriteFn writer() {
    return [this](const std::string& path, const std::string& bytes) {
      std::unique_lock<std::mutex> lock(m_);
      entered_.emplace_back(path, bytes);
      cv_.notify_all();
      cv_.wait(lock, [&] { return open_; });
      if (fail_next_ > 0) {
        --fail_next_;
        throw std::runtime_error("cannot write '" + path + "': No space left on device");
      }
      written_.emplace_back(path, bytes);
    };
  }
  void shut() { set_open(false); }
  void open() { set_open(true); }
  void fail_next(int n) {
    std::lock_guard<std::mutex> lock(m_);
    fail_next_ = n;
  }
  /// Waits until `n` writes have begun (event, not time).
  void await_entered(std::size_t n) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [&] { return entered_.size() >= n; });
  }
  std::vector<std::pair<std::string, std::string>> written() {
    std::lock_guard<std::mutex> lock(m_);
    return written_;
  }

 private:
  void set_open(bool o) {
    std::lock_guard<std::mutex> lock(m_);
    open_ = o;
    cv_.notify_all();
  }
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = true;
  int fail_next_ = 0;
  std::vector<std::pair<std::string, std::string>> entered_, written_;
};

using Writes = std::vector<std::pair<std::string, std::string>>;

TEST(BackgroundReplacer, SubmitReturnsWhileTheDiskIsStuckAndTheNewestContentWins) {
  FakeDisk disk;
  disk.shut();
  BackgroundReplacer r("the test file", {}, disk.writer());
  r.submit("a", "1");
  disk.await_entered(1);  // "1" is being written, and the disk does not answer
  r.submit("a", "2");     // these return although the disk is stuck
  r.submit("a", "3");
  r.submit("a", "4");
  EXPECT_EQ(r.writes_done(), 0u);
  disk.open();
  r.flush();
  EXPECT_EQ(disk.written(), (Writes{{"a", "1"}, {"a", "4"}}));  // 2 and 3 were superseded by 4
  EXPECT_EQ(r.coalesced(), 2u);
  EXPECT_EQ(r.writes_done(), 2u);
}

TEST(BackgroundReplacer, FlushWaitsForOlderSubmitsOfEveryFile) {
  FakeDisk disk;
  disk.shut();
  BackgroundReplacer r("the test file", {}, disk.writer());
  r.submit("b", "b1");
  disk.await_entered(1);
  r.submit("a", "a1");
  auto flushed = std::async(std::launch::async, [&] { r.flush(); });
  EXPECT_EQ(flushed.wait_for(std::chrono::milliseconds(200)), std::future_status::timeout)
      << "flush returned before the stuck write finished";
  disk.open();
  flushed.get();
  EXPECT_EQ(disk.written(), (Writes{{"b", "b1"}, {"a", "a1"}}));
}

TEST(BackgroundReplacer, TheFileWaitingLongestGoesFirst) {
  FakeDisk disk;
  disk.shut();
  BackgroundReplacer r("the test file", {}, disk.writer());
  r.submit("a", "a1");
  disk.await_entered(1);
  r.submit("b", "b1");  // waits from before a's next change, though "a" sorts first
  r.submit("a", "a2");
  disk.open();
  r.flush();
  EXPECT_EQ(disk.written(), (Writes{{"a", "a1"}, {"b", "b1"}, {"a", "a2"}}));
}

TEST(BackgroundReplacer, AFailureIsReportedOnceAndTheRecoveryToo) {
  FakeDisk disk;
  std::vector<std::pair<std::string, std::string>> reports;
  std::mutex m;
  BackgroundReplacer r(
      "the test file",
      [&](const std::string& path, const std::string& error) {
        std::lock_guard<std::mutex> lock(m);
        reports.emplace_back(path, error);
      },
      disk.writer());
  disk.fail_next(3);
  for (int i = 1; i <= 3; ++i) {
    r.submit("a", std::to_string(i));
    r.flush();
    EXPECT_TRUE(r.failing("a")) << i;
  }
  r.submit("a", "4");
  r.flush();
  EXPECT_FALSE(r.failing("a"));
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[0].first, "a");
  EXPECT_NE(reports[0].second.find("No space left on device"), std::string::npos) << reports[0].second;
  EXPECT_EQ(reports[1], (std::pair<std::string, std::string>{"a", ""}));
  EXPECT_EQ(disk.written(), (Writes{{"a", "4"}}));
}

TEST(BackgroundReplacer, TheDestructorWritesWhatIsPendingToTheRealDisk) {
  usar::testing::TempDir dir("usar_replacer");
  const std::string file = (dir.path() / "robot_1.yaml").string();
  {
    BackgroundReplacer r("the operator state file");
    for (int i = 0; i < 50; ++i) r.submit(file, "revision " + std::to_string(i) + "\n");
  }
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "revision 49\n");
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename(), "robot_1.yaml") << "a temporary file was left behind";
}

TEST(BackgroundReplacer, AnUnwritableFolderIsReportedNamingTheFile) {
  usar::testing::TempDir dir("usar_replacer");
  const std::string file = (dir.path() / "missing" / "robot_1.yaml").string();
  std::string error;
  std::mutex m;
  BackgroundReplacer r("the operator state file", [&](const std::string&, const std::string& e) {
    std::lock_guard<std::mutex> lock(m);
    error = e;
  });
  r.submit(file, "x");
  r.flush();
  EXPECT_TRUE(r.failing(file));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_NE(error.find("the operator state file"), std::string::npos) << error;
  EXPECT_NE(error.find("robot_1.yaml"), std::string::npos) << error;
}

TEST(BackgroundReplacer, TheSettledVersionIsTheNewestFinishedWriteAndTheCallerIsWoken) {
  FakeDisk disk;
  disk.shut();
  std::mutex m;
  int wakes = 0;
  BackgroundReplacer r(
      "the test file", {}, disk.writer(), [&] {
        std::lock_guard<std::mutex> lock(m);
        ++wakes;
      });
  EXPECT_EQ(r.settled_version("a"), 0u);
  r.submit("a", "v1", 1);
  disk.await_entered(1);
  r.submit("a", "v2", 2);
  r.submit("a", "v3", 3);
  EXPECT_EQ(r.settled_version("a"), 0u) << "nothing has reached the disk yet";
  disk.open();
  r.flush();
  EXPECT_EQ(r.settled_version("a"), 3u);
  disk.fail_next(1);
  r.submit("a", "v4", 4);
  r.flush();
  EXPECT_EQ(r.settled_version("a"), 4u) << "a failed write settles too (failing() tells)";
  EXPECT_TRUE(r.failing("a"));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(wakes, 3);  // v1, v3, v4
}

}  // namespace
}  // namespace usar::journal
