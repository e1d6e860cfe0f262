#include "sim_service/core/loop_probe.h"

#include <gtest/gtest.h>

#include <sstream>

namespace usar::sim {
namespace {

using std::chrono::microseconds;
const LoopProbe::TimePoint kT0{};

TEST(LoopProbe, PairsAFrameWithTheFirstCommandAnsweringItsTick) {
  LoopProbe dut_(2, 4);
  dut_.frame_written(0, 7, kT0);
  dut_.frame_written(1, 7, kT0 + microseconds(10));
  EXPECT_TRUE(dut_.command_read(1, 7, kT0 + microseconds(510)));
  EXPECT_TRUE(dut_.command_read(0, 7, kT0 + microseconds(900)));
  EXPECT_FALSE(dut_.command_read(0, 7, kT0 + microseconds(2000)));  // a repeat answer is not a sample
  ASSERT_EQ(dut_.samples().size(), 2u);
  EXPECT_EQ(dut_.samples()[0].robot, 1u);
  EXPECT_EQ(dut_.samples()[0].tick, 7u);
  EXPECT_DOUBLE_EQ(dut_.samples()[0].latency_us, 500.0);
  EXPECT_DOUBLE_EQ(dut_.samples()[1].latency_us, 900.0);
  EXPECT_EQ(dut_.unpaired_commands(), 1u);
}

TEST(LoopProbe, ACommandForAnotherTickOrRobotIsNotPaired) {
  LoopProbe dut_(1, 4);
  dut_.frame_written(0, 3, kT0);
  EXPECT_FALSE(dut_.command_read(0, 2, kT0 + microseconds(5)));  // never written
  EXPECT_FALSE(dut_.command_read(0, 7, kT0 + microseconds(5)));  // same slot (7 % 4 == 3), other tick
  EXPECT_FALSE(dut_.command_read(1, 3, kT0 + microseconds(5)));  // no robot 1
  EXPECT_TRUE(dut_.samples().empty());
  EXPECT_EQ(dut_.unpaired_commands(), 3u);
  EXPECT_TRUE(dut_.command_read(0, 3, kT0 + microseconds(5)));  // the control: its own tick pairs
}

TEST(LoopProbe, ARepeatedFrameKeepsItsFirstWriteTime) {
  LoopProbe dut_(1, 4);
  dut_.frame_written(0, 0, kT0);
  dut_.frame_written(0, 0, kT0 + microseconds(500000));  // the lockstep start republishes tick 0
  ASSERT_TRUE(dut_.command_read(0, 0, kT0 + microseconds(500100)));
  EXPECT_DOUBLE_EQ(dut_.samples()[0].latency_us, 500100.0);
}

TEST(LoopProbe, FramesLeavingTheWindowUnansweredAreCounted) {
  LoopProbe dut_(1, 2);
  for (Tick k = 0; k < 5; ++k) dut_.frame_written(0, k, kT0 + microseconds(100 * k));
  EXPECT_EQ(dut_.unanswered_frames(), 3u);  // ticks 0, 1, 2 were overwritten
  EXPECT_FALSE(dut_.command_read(0, 2, kT0 + microseconds(1000)));  // no longer kept
  EXPECT_TRUE(dut_.command_read(0, 4, kT0 + microseconds(1000)));
  dut_.frame_written(0, 6, kT0 + microseconds(1100));  // overwrites tick 4, answered: not counted
  EXPECT_EQ(dut_.unanswered_frames(), 3u);
}

TEST(LoopProbe, WritesOneCsvLinePerSample) {
  LoopProbe dut_(1, 4);
  dut_.frame_written(0, 1, kT0);
  dut_.command_read(0, 1, kT0 + microseconds(250));
  std::ostringstream out;
  dut_.write_csv(out);
  EXPECT_EQ(out.str(), "robot,tick,latency_us\n0,1,250\n");
}

}  // namespace
}  // namespace usar::sim
