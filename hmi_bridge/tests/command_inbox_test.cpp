#include "hmi_bridge/core/command_inbox.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <string>
#include <thread>

namespace usar::bridge {
namespace {

using namespace std::chrono_literals;

// A bound on waiting for an event that must happen (it fails the test instead of hanging ctest).
constexpr auto kEventBound = 30s;

OperatorIntake::Options unlimited() {
  OperatorIntake::Options o;
  o.rate_limit.enabled = false;
  return o;
}

ParticipantKey participant(std::uint8_t n) {
  ParticipantKey k{};
  k[0] = n;
  return k;
}

IntakeItem waypoint_clear(const std::string& id, const std::string& op) {
  WaypointCommand w;
  w.h = {id, op, "robot_1"};
  w.action = WaypointAction::kClear;
  return IntakeItem{OperatorCommand{w}, 0, {}};
}

// Stands in for the round's journal write: blocks the round (an fdatasync on a loaded disk)
// until the test releases it.
class BlockingJournal {
 public:
  void write() {
    std::unique_lock<std::mutex> l(m_);
    writing_ = true;
    cv_.notify_all();
    cv_.wait(l, [&] { return released_; });
    writing_ = false;
    ++written_;
    cv_.notify_all();
  }
  bool wait_writing() {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, kEventBound, [&] { return writing_; });
  }
  bool writing() {
    std::lock_guard<std::mutex> l(m_);
    return writing_;
  }
  void release() {
    std::lock_guard<std::mutex> l(m_);
    released_ = true;
    cv_.notify_all();
  }
  bool wait_written(int n) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, kEventBound, [&] { return written_ >= n; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool writing_ = false, released_ = false;
  int written_ = 0;
};

// The command thread as CommandPath runs it: take a round, then decide and journal it.
class RoundThread {
 public:
  RoundThread(CommandInbox& inbox, BlockingJournal& journal)
      : inbox_(inbox), journal_(journal), thread_([this] {
          while (auto r = inbox_.next()) {
            {
              std::lock_guard<std::mutex> l(m_);
              rounds_.push_back(std::move(*r));
            }
            journal_.write();
          }
        }) {}
  ~RoundThread() {
    journal_.release();
    inbox_.stop();
    thread_.join();
  }
  std::vector<CommandInbox::Round> rounds() {
    std::lock_guard<std::mutex> l(m_);
    return rounds_;
  }

 private:
  CommandInbox& inbox_;
  BlockingJournal& journal_;
  std::mutex m_;
  std::vector<CommandInbox::Round> rounds_;
  std::thread thread_;
};

class CommandInboxTest : public ::testing::Test {
 protected:
  void TearDown() override {
    journal_.release();
    dut_.stop();
  }
  CommandInbox dut_{unlimited()};
  BlockingJournal journal_;
};

// What a DDS thread does on a sample, on its own thread: done, or not within the bound (blocked).
template <class F>
bool returns_while_blocked(F&& f) {
  auto done = std::async(std::launch::async, std::forward<F>(f));
  return done.wait_for(kEventBound) == std::future_status::ready;
}

TEST_F(CommandInboxTest, AStatusIsQueuedWhileARoundIsBlockedInItsJournalWrite) {
  RoundThread rounds(dut_, journal_);
  dut_.push(waypoint_clear("c1", "calm"));
  ASSERT_TRUE(journal_.wait_writing()) << "the round with c1 never reached its journal write";

  // The DDS status thread's share of a sample, while that round is blocked.
  EXPECT_TRUE(returns_while_blocked([&] { dut_.status("robot_1", participant(1)); }))
      << "the status path waited for the round's journal write";
  EXPECT_TRUE(journal_.writing()) << "control: the round must still be blocked when the status was queued";
  EXPECT_EQ(dut_.waiting(), 1u) << "the status waits for the next round";

  journal_.release();
  ASSERT_TRUE(journal_.wait_written(2));
  const auto r = rounds.rounds();
  ASSERT_EQ(r.size(), 2u);
  ASSERT_EQ(r[1].statuses.size(), 1u);
  EXPECT_EQ(r[1].statuses[0].first, "robot_1");
  EXPECT_EQ(r[1].statuses[0].second, participant(1));
}

TEST_F(CommandInboxTest, VerdictsAndCommandsAreQueuedWhileARoundIsBlocked) {
  RoundThread rounds(dut_, journal_);
  dut_.push(waypoint_clear("c1", "calm"));
  ASSERT_TRUE(journal_.wait_writing());
  Reply v;
  v.command_id = "c0";
  v.operator_id = "calm";
  EXPECT_TRUE(returns_while_blocked([&] { dut_.verdict(v); }));
  EXPECT_TRUE(returns_while_blocked([&] { dut_.offer("calm", [] { return waypoint_clear("c2", "calm").message; }); }));
  EXPECT_TRUE(journal_.writing()) << "control: the round must still be blocked";
  journal_.release();
  ASSERT_TRUE(journal_.wait_written(2));
  const auto r = rounds.rounds();
  ASSERT_EQ(r.size(), 2u);
  ASSERT_EQ(r[1].verdicts.size(), 1u);
  EXPECT_EQ(r[1].verdicts[0].command_id, "c0");
  ASSERT_EQ(r[1].items.size(), 1u);
  EXPECT_EQ(header(r[1].items[0]).command_id, "c2");
}

TEST_F(CommandInboxTest, WhatTheFleetSaysIsQueuedWhileARoundIsBlockedAndComesOutInArrivalOrder) {
  RoundThread rounds(dut_, journal_);
  dut_.push(waypoint_clear("c1", "calm"));
  ASSERT_TRUE(journal_.wait_writing());
  AlertKnowledge a;
  a.id = 7;
  a.robot_id = "robot_1";
  EXPECT_TRUE(returns_while_blocked([&] { dut_.learn(a); }));
  EXPECT_TRUE(returns_while_blocked([&] { dut_.learn(CandidateBatch{"robot_1", 12, {}, {}}); }));
  EXPECT_TRUE(returns_while_blocked([&] { dut_.learn(AlertGone{7}); }));
  EXPECT_TRUE(journal_.writing()) << "control: the round must still be blocked";
  journal_.release();
  ASSERT_TRUE(journal_.wait_written(2));
  const auto r = rounds.rounds();
  ASSERT_EQ(r.size(), 2u);
  ASSERT_EQ(r[1].knowledge.size(), 3u);
  EXPECT_EQ(std::get<AlertKnowledge>(r[1].knowledge[0]).id, 7u);
  EXPECT_EQ(std::get<CandidateBatch>(r[1].knowledge[1]).tick, 12u);
  EXPECT_EQ(std::get<AlertGone>(r[1].knowledge[2]).id, 7u);
}

TEST_F(CommandInboxTest, AStatusFromTheSamePublisherIsNotQueuedAgainButANewPublisherIs) {
  dut_.status("robot_1", participant(1));
  dut_.status("robot_1", participant(1));  // the running controller's next sample: nothing changes
  dut_.status("robot_2", participant(1));
  EXPECT_EQ(dut_.waiting(), 2u);
  auto r = dut_.next();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->statuses.size(), 2u);
  EXPECT_EQ(r->statuses[0].first, "robot_1");
  EXPECT_EQ(r->statuses[1].first, "robot_2");

  dut_.status("robot_1", participant(1));
  EXPECT_EQ(dut_.waiting(), 0u) << "unchanged after the round took it";
  dut_.status("robot_1", participant(2));  // a restarted controller: its route must be checked again
  EXPECT_EQ(dut_.waiting(), 1u);
  r = dut_.next();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->statuses.size(), 1u);
  EXPECT_EQ(r->statuses[0].second, participant(2));
}

TEST_F(CommandInboxTest, ARoundTakesStatusesVerdictsAndOneCommandPerOperator) {
  for (int i = 0; i < 5; ++i) dut_.push(waypoint_clear("f" + std::to_string(i), "flood"));
  dut_.push(waypoint_clear("c1", "calm"));
  Reply v;
  v.command_id = "f-1";
  dut_.verdict(v);
  dut_.status("robot_1", participant(1));
  const auto r = dut_.next();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->statuses.size(), 1u);
  EXPECT_EQ(r->verdicts.size(), 1u);
  EXPECT_EQ(r->items.size(), 2u) << "one of the flood's, one of calm's";
  EXPECT_EQ(dut_.waiting(), 4u);
}

TEST_F(CommandInboxTest, StopEndsAWaitingNext) {
  auto taken = std::async(std::launch::async, [&] { return dut_.next().has_value(); });
  dut_.stop();
  ASSERT_EQ(taken.wait_for(kEventBound), std::future_status::ready);
  EXPECT_FALSE(taken.get());
}

}  // namespace
}  // namespace usar::bridge
