// The lockstep start's holds (ArenaWait, BridgeWait), without DDS.
#include <gtest/gtest.h>

#include "robot_controller/core/start_hold.h"

namespace usar::controller {
namespace {

using Clock = BridgeWait::Clock;

Clock::time_point at(double s) {
  return Clock::time_point{} + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

TEST(ArenaWaitTest, AKnownArenaHoldsNothing) {
  ArenaWait dut_;
  EXPECT_FALSE(dut_.holds(true, true));
  EXPECT_FALSE(dut_.holds(true, false));
}

TEST(ArenaWaitTest, AnUnknownArenaHoldsUntilEnoughFramesCame) {
  ArenaWait dut_;
  for (int i = 1; i < kArenaWaitFrames; ++i) EXPECT_TRUE(dut_.holds(false, true)) << i;
  // Asking again without a new frame counts nothing.
  EXPECT_TRUE(dut_.holds(false, false));
  EXPECT_FALSE(dut_.holds(false, true));
  EXPECT_FALSE(dut_.holds(false, false));
}

TEST(BridgeWaitTest, OffOrABridgeHereHoldsNothing) {
  BridgeWait off(false);
  EXPECT_EQ(off.holds(false, at(0.0)), BridgeWait::Verdict::kGo);
  BridgeWait dut_(true);
  EXPECT_EQ(dut_.holds(true, at(0.0)), BridgeWait::Verdict::kGo);
}

TEST(BridgeWaitTest, HoldsFromTheFirstAskUntilTheWaitRunsOutThenNeverAgain) {
  BridgeWait dut_(true);
  EXPECT_EQ(dut_.holds(false, at(100.0)), BridgeWait::Verdict::kHold);
  EXPECT_EQ(dut_.holds(false, at(100.0 + kLockstepStartWaitS - 0.01)), BridgeWait::Verdict::kHold);
  EXPECT_EQ(dut_.holds(false, at(100.0 + kLockstepStartWaitS)), BridgeWait::Verdict::kGaveUp);
  EXPECT_EQ(dut_.holds(false, at(100.0 + kLockstepStartWaitS + 1.0)), BridgeWait::Verdict::kGo);
}

TEST(BridgeWaitTest, ABridgeThatCameEndsTheHold) {
  BridgeWait dut_(true);
  EXPECT_EQ(dut_.holds(false, at(0.0)), BridgeWait::Verdict::kHold);
  EXPECT_EQ(dut_.holds(true, at(1.0)), BridgeWait::Verdict::kGo);
}

}  // namespace
}  // namespace usar::controller
