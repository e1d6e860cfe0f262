// The secure profile's rule that a robot's partition carries only that robot's commands
// (sim_service/core/partition_guard.h; docs/security.md), without DDS.
#include <gtest/gtest.h>

#include "sim_service/core/partition_guard.h"

namespace usar::sim {
namespace {

class PartitionGuardTest : public ::testing::Test {
 protected:
  PartitionGuard dut_{3};
};

TEST_F(PartitionGuardTest, AcceptsTheRobotOfItsOwnPartition) {
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(dut_.check(i, static_cast<int>(i)), PartitionGuard::Verdict::kAccept);
  EXPECT_EQ(dut_.refused_total(), 0u);
}

TEST_F(PartitionGuardTest, RefusesAnotherRobotsCommandAndLogsOnlyTheFirstPerPartition) {
  EXPECT_EQ(dut_.check(0, 2), PartitionGuard::Verdict::kRefuseFirst);  // robot_3's command in robot_1's partition
  EXPECT_EQ(dut_.check(0, 2), PartitionGuard::Verdict::kRefuse);
  EXPECT_EQ(dut_.check(0, 1), PartitionGuard::Verdict::kRefuse);
  EXPECT_EQ(dut_.check(1, 0), PartitionGuard::Verdict::kRefuseFirst);  // another partition: its own first
  EXPECT_EQ(dut_.refused(0), 3u);
  EXPECT_EQ(dut_.refused(1), 1u);
  EXPECT_EQ(dut_.refused(2), 0u);
  EXPECT_EQ(dut_.refused_total(), 4u);
  // The partition's own robot still passes after the refusals.
  EXPECT_EQ(dut_.check(0, 0), PartitionGuard::Verdict::kAccept);
}

TEST_F(PartitionGuardTest, RefusesAnUnknownRobotAndAnUnknownPartition) {
  EXPECT_EQ(dut_.check(2, -1), PartitionGuard::Verdict::kRefuseFirst);
  EXPECT_EQ(dut_.check(7, 7), PartitionGuard::Verdict::kRefuse);
  EXPECT_EQ(dut_.refused(7), 0u);
}

}  // namespace
}  // namespace usar::sim
