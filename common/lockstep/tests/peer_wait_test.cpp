// The lockstep's waiting rule: wait for a live peer, time out only on a gone one, fail on a wedged one.
#include <gtest/gtest.h>

#include "common/lockstep/operator_gate.h"
#include "common/lockstep/peer_wait.h"

namespace usar::lockstep {
namespace {

WriterKey key(std::uint8_t n) {
  WriterKey k{};
  k[15] = n;
  return k;
}

constexpr double kTimeout = 2.0;
constexpr double kWedged = 120.0;

// The control: today's rule (a tick waits at most the timeout) would give up at 2 s on a live
// peer; this one keeps waiting for it, whatever the load made it slow by.
TEST(PeerWait, WaitsForALivePeerPastTheTimeoutAndUpToTheWedgedBound) {
  PeerWait w(kTimeout, kWedged);
  w.begin(100.0);
  EXPECT_EQ(w.decide(100.0, 1, 0), WaitVerdict::kWait);
  EXPECT_EQ(w.decide(100.0 + kTimeout, 1, 0), WaitVerdict::kWait) << "alive: the timeout does not apply";
  EXPECT_EQ(w.decide(105.0, 1, 0), WaitVerdict::kWait) << "a 5-s SIGSTOP is waited out";
  EXPECT_EQ(w.decide(100.0 + kWedged - 0.001, 1, 0), WaitVerdict::kWait);
  EXPECT_EQ(w.decide(100.0 + kWedged, 1, 0), WaitVerdict::kWedged) << "alive but silent for the bound: a failure";
  EXPECT_STREQ(verdict_name(WaitVerdict::kWedged), "wedged");
}

TEST(PeerWait, GivesUpOnGonePeersAfterTheTimeoutCountedFromWhenOnlyTheyAreLeft) {
  PeerWait w(kTimeout, kWedged);
  w.begin(0.0);
  EXPECT_EQ(w.decide(0.0, 0, 1), WaitVerdict::kWait);
  EXPECT_EQ(w.decide(1.999, 0, 1), WaitVerdict::kWait);
  EXPECT_DOUBLE_EQ(w.next_check_s(1.0), kTimeout);
  EXPECT_EQ(w.decide(kTimeout, 0, 1), WaitVerdict::kGoOn) << "a killed controller's robots do not stop the others";

  // A live peer and a gone one: the live one is waited for; the gone one's timeout starts after.
  w.begin(10.0);
  EXPECT_EQ(w.decide(10.0, 1, 1), WaitVerdict::kWait);
  EXPECT_EQ(w.decide(15.0, 1, 1), WaitVerdict::kWait);
  EXPECT_EQ(w.decide(16.0, 0, 1), WaitVerdict::kWait) << "the gone peer's time counts from 16 s";
  EXPECT_EQ(w.decide(17.9, 0, 1), WaitVerdict::kWait);
  EXPECT_EQ(w.decide(18.0, 0, 1), WaitVerdict::kGoOn);
  EXPECT_EQ(w.waited_s(18.0), 8.0);
}

TEST(PeerWait, ACompleteTickGoesOnAtOnceAndEachTickWaitsAfresh) {
  PeerWait w(kTimeout, kWedged);
  w.begin(0.0);
  EXPECT_EQ(w.decide(0.0, 0, 0), WaitVerdict::kGoOn);
  EXPECT_EQ(w.decide(119.0, 1, 0), WaitVerdict::kWait);
  w.begin(119.0);
  EXPECT_EQ(w.decide(200.0, 1, 0), WaitVerdict::kWait) << "the bound is per tick";
  EXPECT_DOUBLE_EQ(w.next_check_s(200.0), 119.0 + kWedged);
}

TEST(PeerLiveness, APeerIsAliveWhileTheWriterOfItsLastAnswerIsMatched) {
  PeerLiveness l;
  EXPECT_FALSE(l.alive("robot_1")) << "never answered: gone";
  l.writer_matched(key(1), true);
  l.answered_by("robot_1", key(1));
  l.answered_by("robot_2", key(1));  // one controller hosting two robots
  EXPECT_TRUE(l.alive("robot_1"));
  EXPECT_TRUE(l.alive("robot_2"));
  l.writer_matched(key(1), false);  // its participant's lease ran out, or it left
  EXPECT_FALSE(l.alive("robot_1"));
  EXPECT_FALSE(l.alive("robot_2"));
  l.writer_matched(key(1), true);  // an unmatched writer does not come back
  EXPECT_FALSE(l.alive("robot_1"));
  l.writer_matched(key(2), true);  // a restarted controller: alive once it answers
  EXPECT_FALSE(l.alive("robot_1"));
  l.answered_by("robot_1", key(2));
  EXPECT_TRUE(l.alive("robot_1"));
}

TEST(PeerLiveness, ASupervisorsWordThatAProcessIsNotRunningMakesItsWriterDead) {
  PeerLiveness l;
  l.writer_matched(key(1), true);
  l.answered_by("robot_1", key(1));
  l.supervisor_says("robot_1", true);
  EXPECT_TRUE(l.alive("robot_1"));
  l.supervisor_says("robot_1", false);  // killed: discovery still lists its writer for the lease
  EXPECT_FALSE(l.alive("robot_1"));
  l.answered_by("robot_1", key(1));  // a sample of it still on its way
  EXPECT_FALSE(l.alive("robot_1"));
  l.supervisor_says("robot_1", true);  // restarted: its new writer answers
  EXPECT_FALSE(l.alive("robot_1"));
  l.writer_matched(key(2), true);
  l.answered_by("robot_1", key(2));
  EXPECT_TRUE(l.alive("robot_1"));
}

TEST(OperatorGate, CountsTheMissingOperatorsThatAreAlive) {
  OperatorGate g(2, 5);
  PeerLiveness l;
  EXPECT_EQ(g.missing(0), 2);
  EXPECT_EQ(g.missing_alive(0, l), 0) << "none reported yet: none is known alive";
  l.writer_matched(key(1), true);
  l.writer_matched(key(2), true);
  g.ready("op_a", 0);
  l.answered_by("op_a", key(1));
  g.ready("op_b", 0);
  l.answered_by("op_b", key(2));
  EXPECT_EQ(g.missing(5), 2);
  EXPECT_EQ(g.missing_alive(5, l), 2);
  l.writer_matched(key(2), false);
  EXPECT_EQ(g.missing_alive(5, l), 1) << "op_b is gone";
  g.ready("op_a", 5);
  EXPECT_EQ(g.missing(5), 1);
  EXPECT_EQ(g.missing_alive(5, l), 0);
}

// The intervention service takes a tick incomplete only once the sim has moved past it (it gave up
// on a gone peer) and the timeout passed; while the sim still waits there, only the wedged bound.
TEST(MayForceTick, OnlyOnceTheSimMovedPastTheTickOrAtTheWedgedBound) {
  EXPECT_FALSE(may_force_tick(21, std::nullopt, 5.0, kTimeout, kWedged)) << "no clock yet";
  EXPECT_FALSE(may_force_tick(21, Tick{21}, 5.0, kTimeout, kWedged)) << "the sim waits at 21 (a stopped controller)";
  EXPECT_FALSE(may_force_tick(21, Tick{22}, 1.0, kTimeout, kWedged)) << "the sim moved on, the timeout has not passed";
  EXPECT_TRUE(may_force_tick(21, Tick{22}, 2.5, kTimeout, kWedged)) << "the sim gave up on a gone peer";
  EXPECT_TRUE(may_force_tick(21, Tick{21}, kWedged, kTimeout, kWedged));
}

// Over rounds: the wait for a tick counts from the round it became the one waited for, and the
// newest tick the sim announced counts, in whatever order the clock's samples came.
TEST(TickForcing, CountsEachTicksWaitFromWhenItBecameTheOneWaitedFor) {
  TickForcing f(kTimeout, kWedged);
  f.begin(10.0);
  EXPECT_FALSE(f.may_force(10.0 + kWedged - 0.001)) << "no clock yet: only the wedged bound";
  EXPECT_TRUE(f.may_force(10.0 + kWedged)) << "tick 0 waited for since begin()";

  f.waiting_for(21, 100.0);
  f.sim_at(22);
  f.sim_at(20);  // an older clock sample arriving late does not move the newest back
  EXPECT_FALSE(f.may_force(101.0)) << "the sim moved past 21, the timeout has not passed";
  EXPECT_TRUE(f.may_force(102.5)) << "the sim gave up on a gone peer, 2.5 s ago";
  f.waiting_for(21, 102.5);  // the same tick: its wait goes on
  EXPECT_TRUE(f.may_force(102.5));

  // The control: a new tick starts its own wait, and one the sim still waits at is not forced.
  f.waiting_for(22, 103.0);
  EXPECT_FALSE(f.may_force(105.5)) << "the sim waits at 22 (a stopped controller): wait for it";
  f.sim_at(23);
  EXPECT_TRUE(f.may_force(105.5));
  EXPECT_FALSE(f.may_force(104.0)) << "22 waited for since 103.0 only";
}

}  // namespace
}  // namespace usar::lockstep
