// HandshakeWatch (common/core/handshake_watch.h): which secure peers' handshakes have stalled.
#include "common/core/handshake_watch.h"

#include <gtest/gtest.h>

namespace usar {
namespace {

TEST(HandshakeWatch, ASecurePeerNeitherAuthenticatedNorRefusedStallsAfterTheTimeout) {
  HandshakeWatch dut_;
  dut_.discovered("p1", "usar_intervention", true, 10.0);
  EXPECT_FALSE(dut_.stalled(24.9, 15.0));
  const auto s = dut_.stalled(25.0, 15.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->peer, "p1");
  EXPECT_EQ(s->name, "usar_intervention");
  EXPECT_DOUBLE_EQ(s->waited_s, 15.0);
}

TEST(HandshakeWatch, AnAuthenticatedOrRefusedPeerNeverStalls) {
  HandshakeWatch dut_;
  dut_.discovered("a", "usar_sim", true, 0.0);
  dut_.discovered("r", "other_ca", true, 0.0);
  dut_.ended("a", true);
  dut_.ended("r", false);
  EXPECT_FALSE(dut_.stalled(100.0, 15.0));
  EXPECT_EQ(dut_.authenticated(), 1u);
  EXPECT_EQ(dut_.not_authenticated(), std::vector<std::string>{"'other_ca'"});
}

TEST(HandshakeWatch, AParticipantWithoutSecurityIsNoStallButIsListedAsNotAuthenticated) {
  HandshakeWatch dut_;
  dut_.discovered("o", "outsider", false, 0.0);
  EXPECT_FALSE(dut_.stalled(100.0, 15.0));
  EXPECT_EQ(dut_.not_authenticated(), std::vector<std::string>{"'outsider'"});
}

TEST(HandshakeWatch, ARediscoveryKeepsTheFirstTimeAndARemovalStartsAfresh) {
  HandshakeWatch dut_;
  dut_.discovered("p", "usar_hmi_bridge", true, 0.0);
  dut_.discovered("p", "usar_hmi_bridge", true, 10.0);  // another announcement
  EXPECT_TRUE(dut_.stalled(15.0, 15.0));
  dut_.removed("p");
  EXPECT_FALSE(dut_.stalled(15.0, 15.0));
  dut_.discovered("p", "usar_hmi_bridge", true, 20.0);
  EXPECT_FALSE(dut_.stalled(34.0, 15.0));
  EXPECT_TRUE(dut_.stalled(35.0, 15.0));
}

TEST(HandshakeWatch, TheAuthenticationCallbackMayComeBeforeTheDiscovery) {
  HandshakeWatch dut_;
  dut_.ended("p", true);
  dut_.discovered("p", "usar_sim", true, 0.0);
  EXPECT_FALSE(dut_.stalled(100.0, 15.0));
  EXPECT_EQ(dut_.authenticated(), 1u);
  EXPECT_TRUE(dut_.not_authenticated().empty());
}

TEST(HandshakeWatch, TheOldestOfSeveralStalledPeersIsNamed) {
  HandshakeWatch dut_;
  dut_.discovered("b", "usar_controller_robot_2", true, 5.0);
  dut_.discovered("a", "usar_intervention", true, 2.0);
  dut_.discovered("c", "usar_sim", true, 1.0);
  dut_.ended("c", true);
  const auto s = dut_.stalled(30.0, 15.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->name, "usar_intervention");
  EXPECT_DOUBLE_EQ(s->waited_s, 28.0);
}

// Past the launcher's bound for one peer (launch.restart.max_handshake_restarts, per peer) that
// peer's stalls are ignored, said once; a stall with any other peer still counts.
TEST(HandshakeWatch, AnIgnoredPeerNeverStallsAndIsSaidOnceWhileAnotherStillStalls) {
  HandshakeWatch dut_;
  dut_.ignore("outsider");
  dut_.discovered("outsider", "hostile_operator_alice", true, 0.0);
  EXPECT_FALSE(dut_.stalled(100.0, 15.0));
  EXPECT_TRUE(dut_.take_ignored_stalls(14.0, 15.0).empty());
  const auto said = dut_.take_ignored_stalls(15.0, 15.0);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].peer, "outsider");
  EXPECT_EQ(said[0].name, "hostile_operator_alice");
  EXPECT_TRUE(dut_.take_ignored_stalls(100.0, 15.0).empty());  // once
  dut_.discovered("sim", "usar_sim", true, 50.0);
  const auto s = dut_.stalled(65.0, 15.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->peer, "sim");
  EXPECT_TRUE(dut_.take_ignored_stalls(100.0, 15.0).empty());  // the sim is not ignored
}

}  // namespace
}  // namespace usar
