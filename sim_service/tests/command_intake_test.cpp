// The sim's command intake (sim_service/core/command_intake.h) without DDS: each decision a
// velocity command meets on its way to the loop (accepted, refused for its partition, dropped
// for an unknown robot), the loop probe's pairing and the deadline lapses by instance.
#include <gtest/gtest.h>

#include <chrono>

#include "sim_service/core/command_intake.h"

namespace usar::sim {
namespace {

using TimePoint = LoopProbe::TimePoint;

InstanceKey key(std::uint8_t n) {
  InstanceKey k{};
  k[0] = n;
  return k;
}

IncomingCommand command(int robot, Tick tick, std::optional<std::size_t> partition = std::nullopt,
                        TimePoint at = TimePoint{}) {
  IncomingCommand c;
  c.robot = robot;
  c.v = Velocity{0.5, -0.1};
  c.tick = tick;
  c.partition_robot = partition;
  c.instance = key(static_cast<std::uint8_t>(robot + 1));
  c.read_at = at;
  return c;
}

class CommandIntakeTest : public ::testing::Test {
 protected:
  CommandIntake dut_{3, false};
};

TEST_F(CommandIntakeTest, QueuesAKnownRobotsCommandInArrivalOrder) {
  EXPECT_EQ(dut_.receive(command(2, 7)).verdict, IntakeVerdict::kAccepted);
  EXPECT_EQ(dut_.receive(command(0, 8)).verdict, IntakeVerdict::kAccepted);
  ASSERT_EQ(dut_.pending().size(), 2u);
  EXPECT_EQ(dut_.pending()[0].robot, 2);
  EXPECT_EQ(dut_.pending()[0].tick, 7u);
  EXPECT_DOUBLE_EQ(dut_.pending()[0].v.linear, 0.5);
  EXPECT_DOUBLE_EQ(dut_.pending()[0].v.angular, -0.1);
  EXPECT_EQ(dut_.pending()[1].robot, 0);
  EXPECT_EQ(dut_.accepted_total(), 2u);
  EXPECT_EQ(dut_.unknown_robot_total(), 0u);
  EXPECT_EQ(dut_.refused_partition_total(), 0u);
}

TEST_F(CommandIntakeTest, DropsAnUnknownRobotsCommandAndCountsIt) {
  EXPECT_EQ(dut_.receive(command(-1, 1)).verdict, IntakeVerdict::kUnknownRobot);
  EXPECT_EQ(dut_.receive(command(3, 1)).verdict, IntakeVerdict::kUnknownRobot);  // beyond the world's robots
  EXPECT_TRUE(dut_.pending().empty());
  EXPECT_EQ(dut_.unknown_robot_total(), 2u);
  EXPECT_EQ(dut_.accepted_total(), 0u);
  // Control: a known robot's command still passes.
  EXPECT_EQ(dut_.receive(command(1, 1)).verdict, IntakeVerdict::kAccepted);
  EXPECT_EQ(dut_.pending().size(), 1u);
}

TEST_F(CommandIntakeTest, SecureProfileAcceptsOnlyThePartitionsOwnRobot) {
  EXPECT_EQ(dut_.receive(command(1, 4, 1)).verdict, IntakeVerdict::kAccepted);  // control: its own partition
  EXPECT_EQ(dut_.receive(command(2, 4, 0)).verdict, IntakeVerdict::kRefusedPartitionFirst);
  EXPECT_EQ(dut_.receive(command(2, 5, 0)).verdict, IntakeVerdict::kRefusedPartition);
  EXPECT_EQ(dut_.receive(command(0, 5, 2)).verdict, IntakeVerdict::kRefusedPartitionFirst);  // another partition's first
  // An id the world does not have, in a partition: refused by the partition rule (counted there).
  EXPECT_EQ(dut_.receive(command(-1, 5, 1)).verdict, IntakeVerdict::kRefusedPartitionFirst);
  ASSERT_EQ(dut_.pending().size(), 1u);
  EXPECT_EQ(dut_.pending()[0].robot, 1);
  EXPECT_EQ(dut_.refused_partition_total(), 4u);
  EXPECT_EQ(dut_.unknown_robot_total(), 0u);
  EXPECT_EQ(dut_.accepted_total(), 1u);
}

TEST_F(CommandIntakeTest, TakeEmptiesTheInboxAndKeepsItsBuffer) {
  dut_.receive(command(0, 1));
  dut_.receive(command(1, 1));
  std::vector<PendingCommand> batch{{2, Velocity{}, 99}};  // a previous batch: cleared
  dut_.take_commands(batch);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_EQ(batch[0].robot, 0);
  EXPECT_TRUE(dut_.pending().empty());
  EXPECT_GE(dut_.pending().capacity(), 2u);
  dut_.receive(command(2, 2));
  dut_.take_commands(batch);
  ASSERT_EQ(batch.size(), 1u);
  EXPECT_EQ(batch[0].robot, 2);
}

TEST_F(CommandIntakeTest, DeadlineLapseOnlyForAnInstanceThatCarriedACommand) {
  EXPECT_FALSE(dut_.deadline_missed(key(2)));  // robot 1 never sent a command: nothing lapsed
  EXPECT_FALSE(dut_.has_deadline_notes());
  dut_.receive(command(1, 1));
  EXPECT_TRUE(dut_.deadline_missed(key(2)));
  EXPECT_TRUE(dut_.deadline_missed(key(2)));
  EXPECT_FALSE(dut_.deadline_missed(key(3)));
  std::vector<int> notes{7};
  dut_.take_deadline_notes(notes);
  EXPECT_EQ(notes, (std::vector<int>{1, 1}));
  EXPECT_FALSE(dut_.has_deadline_notes());
  // A refused command teaches the intake no instance.
  dut_.receive(command(2, 1, 0));
  EXPECT_FALSE(dut_.deadline_missed(key(3)));
}

TEST(CommandIntakeProbeTest, PairsTheFirstAnswerOfAWrittenFrame) {
  CommandIntake dut(2, true);
  ASSERT_NE(dut.loop_probe(), nullptr);
  const TimePoint t0{std::chrono::milliseconds(100)};
  dut.frame_written(0, 5, t0);
  const auto first = dut.receive(command(0, 5, std::nullopt, t0 + std::chrono::microseconds(250)));
  EXPECT_EQ(first.verdict, IntakeVerdict::kAccepted);
  EXPECT_TRUE(first.probe_paired);
  // A repeat answer of the same frame and an answer of a frame not written: queued, not paired.
  EXPECT_FALSE(dut.receive(command(0, 5, std::nullopt, t0 + std::chrono::milliseconds(1))).probe_paired);
  EXPECT_FALSE(dut.receive(command(1, 5, std::nullopt, t0 + std::chrono::milliseconds(1))).probe_paired);
  EXPECT_EQ(dut.pending().size(), 3u);
  ASSERT_EQ(dut.loop_probe()->samples().size(), 1u);
  EXPECT_DOUBLE_EQ(dut.loop_probe()->samples()[0].latency_us, 250.0);
  EXPECT_EQ(dut.loop_probe()->unpaired_commands(), 2u);
  // A refused command never reaches the probe.
  dut.frame_written(1, 6, t0);
  EXPECT_EQ(dut.receive(command(-1, 6, 1, t0)).verdict, IntakeVerdict::kRefusedPartitionFirst);
  EXPECT_EQ(dut.loop_probe()->unpaired_commands(), 2u);
  EXPECT_TRUE(dut.receive(command(1, 6, 1, t0)).probe_paired);
}

TEST(CommandIntakeProbeTest, WithoutAProbeNothingPairs) {
  CommandIntake dut(1, false);
  EXPECT_EQ(dut.loop_probe(), nullptr);
  dut.frame_written(0, 1, TimePoint{});
  EXPECT_FALSE(dut.receive(command(0, 1)).probe_paired);
}

}  // namespace
}  // namespace usar::sim
