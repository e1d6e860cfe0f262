// The sim's barrier and operator gate, progress gates and the registry's tick delay.
#include <gtest/gtest.h>

#include "common/lockstep/barrier.h"
#include "common/lockstep/operator_gate.h"
#include "common/lockstep/progress_gate.h"
#include "common/lockstep/protocol.h"
#include "common/lockstep/tick_delay.h"

namespace usar::lockstep {
namespace {

TEST(Barrier, CompletesWhenEveryRobotAnsweredTheCurrentTick) {
  Barrier b(3);
  b.begin(7);
  EXPECT_FALSE(b.complete());
  b.answer(0, 7);
  b.answer(0, 7);  // a repeated answer counts once
  b.answer(1, 6);  // an answer to another tick does not count
  b.answer(5, 7);  // nor one from a robot that does not exist
  EXPECT_EQ(b.missing(), 2u);
  b.answer(1, 7);
  b.answer(2, 7);
  EXPECT_TRUE(b.complete());
  b.begin(8);
  EXPECT_EQ(b.missing(), 3u);
  EXPECT_FALSE(b.answered(0));
}

// The sim waits for its operators only at their decision ticks, and for each of them.
TEST(OperatorGate, WaitsAtDecisionTicksForEveryOperator) {
  OperatorGate off(0, 5);
  EXPECT_FALSE(off.enabled());
  EXPECT_FALSE(off.decision_tick(0));
  EXPECT_TRUE(off.satisfied(0)) << "no operators: nothing to wait for";

  OperatorGate g(2, 5);
  EXPECT_TRUE(g.decision_tick(0));
  EXPECT_TRUE(g.decision_tick(10));
  EXPECT_FALSE(g.decision_tick(7));
  EXPECT_EQ(g.missing(0), 2);
  g.ready("alice", 0);
  EXPECT_FALSE(g.satisfied(0)) << "one of two operators";
  g.ready("alice", 5);  // one operator counts once, whatever it reports
  EXPECT_EQ(g.missing(5), 1);
  g.ready("bob", 5);
  EXPECT_TRUE(g.satisfied(5));
  EXPECT_TRUE(g.satisfied(0)) << "ready for a later tick is ready for an earlier one";
  EXPECT_FALSE(g.satisfied(10));
  g.ready("bob", 0);  // a new run: ticks went back
  EXPECT_FALSE(g.satisfied(5));
}

TEST(OperatorGate, EveryTickWhenThePeriodIsBelowOne) {
  OperatorGate g(1, 0);
  for (Tick k = 0; k < 4; ++k) EXPECT_TRUE(g.decision_tick(k)) << k;
}

TEST(ProgressGate, OpensOnceTheProgressCoversTheTickAndItsRecordsHaveArrived) {
  ProgressGate g;
  EXPECT_FALSE(g.complete_through(0)) << "nothing is known before the producer reports";
  g.on_progress(10, 0);  // decided through tick 10, no record written yet
  EXPECT_TRUE(g.complete_through(10));
  EXPECT_FALSE(g.complete_through(11));
  g.on_progress(Progress{20, 7});  // records up to number 7 were written before this progress
  EXPECT_FALSE(g.complete_through(20)) << "the progress overtook its records";
  EXPECT_FALSE(g.complete_through(12)) << "the newest progress is the only one kept: its records may be older ones";
  g.on_record(5);
  EXPECT_FALSE(g.complete_through(20));
  g.on_record(7);
  EXPECT_TRUE(g.complete_through(20));
  g.on_record(6);  // an older one, superseded: nothing changes
  EXPECT_TRUE(g.complete_through(20));
  g.on_progress(22, 9);
  g.on_record(12);  // a record newer than any progress: covers everything before it
  EXPECT_TRUE(g.complete_through(22));
  g.reset();  // a new run: wait for its progress; sequence numbers go on growing
  EXPECT_FALSE(g.complete_through(0));
  g.on_progress(4, 12);
  EXPECT_TRUE(g.complete_through(4));
}

// What a tick that uses records `delay` ticks after their decision waits for.
TEST(ProgressGate, CoversADelayedTickUnlessTheProducerReportedAndLagsBehindIt) {
  ProgressGate g;
  EXPECT_TRUE(g.covers_delayed(25, 10)) << "a producer that never reported is not waited for";
  g.on_progress(12, 3);
  EXPECT_TRUE(g.covers_delayed(9, 10)) << "nothing is due before the delay";
  EXPECT_FALSE(g.covers_delayed(22, 10)) << "decided through 12, its record 3 not here";
  g.on_record(3);
  EXPECT_TRUE(g.covers_delayed(22, 10));
  EXPECT_FALSE(g.covers_delayed(23, 10)) << "tick 13 is not decided yet";
}

struct Record {
  std::uint32_t id = 0;
};

std::vector<std::uint32_t> ids(const std::vector<Record>& rs) {
  std::vector<std::uint32_t> out;
  for (const auto& r : rs) out.push_back(r.id);
  return out;
}

TEST(TickDelay, AppliesRecordsAFixedDelayAfterTheirDecisionInOrderAndCountsLateOnes) {
  TickDelay<Record> d(10);
  d.add(20, 5, {5});
  d.add(20, 3, {3});
  d.add(12, 4, {4});
  EXPECT_EQ(d.pending(), 3u);
  EXPECT_TRUE(d.due(21).empty());
  EXPECT_EQ(ids(d.due(22)), std::vector<std::uint32_t>({4}));
  EXPECT_EQ(ids(d.due(30)), std::vector<std::uint32_t>({3, 5})) << "same decision tick: by key";
  EXPECT_EQ(d.late(), 0u);
  EXPECT_TRUE(d.overdue(20)) << "tick 30 has been taken";
  EXPECT_FALSE(d.overdue(21));
  d.add(15, 6, {6});  // was due at 25, arrives at 30: handed out at once
  EXPECT_EQ(d.late(), 1u);
  EXPECT_EQ(ids(d.due(30)), std::vector<std::uint32_t>({6}));
  EXPECT_TRUE(d.due(29).empty()) << "time does not go back";
}

TEST(TickDelay, RecordsOfOneTickAndKeyKeepTheirOrderAndANewRunForgetsThePending) {
  TickDelay<Record> d(kRegistryDelayTicks);
  d.add(1, 7, {1});
  d.add(1, 7, {2});  // a newer version of the same record, decided at the same tick
  d.add(0, 9, {3});
  EXPECT_EQ(ids(d.due(11)), std::vector<std::uint32_t>({3, 1, 2}));
  d.add(5, 1, {4});
  d.reset();
  EXPECT_EQ(d.pending(), 0u);
  EXPECT_FALSE(d.overdue(0)) << "a new run starts with nothing taken";
}

}  // namespace
}  // namespace usar::lockstep
