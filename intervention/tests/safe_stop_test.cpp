// safe_stop recogniser: the simulation's safe stops.
#include <gtest/gtest.h>

#include "intervention/core/recognisers/safe_stop.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

using test::config_of;
using test::replay;
using test::Sequence;

test::Replay run(int stop_from, int stop_until, bool stale = false, bool never_commanded = false) {
  Sequence s;
  s.repeat(40, {0.0, 0.0}, {0.0, 0.0});
  return replay(config_of("safe_stop"), s.cycles(), 5, [=](std::size_t i, PerceptionMemory& m, SharedKnowledge&) {
    SimActuatorState& a = m.actuator;
    a.known = true;
    a.tick = stale ? 0 : m.newest().tick;
    const bool stopped = static_cast<int>(i) >= stop_from && static_cast<int>(i) < stop_until;
    a.safe_stopped = stopped && !never_commanded;
    a.stop_reason = never_commanded ? "no velocity command received yet"
                                    : stopped ? "safe stop: no velocity command for 0.4 s (timeout 0.3 s)" : "";
    if (!stopped) a.last_command_tick = m.newest().tick;
  });
}

TEST(SafeStop, ASafeStopRaisesWithTheSimulationsReasonAndClearsWhenCommandsResume) {
  const auto r = run(10, 20);
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  const Alert& a = r.of(AlertEventKind::kRaised)[0]->alert;
  EXPECT_EQ(a.raised_tick, 10u);
  EXPECT_NE(a.message.find("no velocity command for 0.4 s"), std::string::npos) << a.message;
  ASSERT_EQ(r.of(AlertEventKind::kResolved).size(), 1u);
  EXPECT_NEAR(r.of(AlertEventKind::kResolved)[0]->at.seconds(), 2.4, 1e-9);
}

TEST(SafeStop, NearMissesAreQuiet) {
  EXPECT_EQ(run(0, 0).active_count(), 0) << "never stopped";
  EXPECT_EQ(run(0, 40, false, true).active_count(), 0) << "never commanded is not a safe stop";
  EXPECT_GT(run(0, 40, true).active_count(), 0) << "within stale_ticks at first";
  EXPECT_EQ(run(0, 40, true).active.back(), false) << "a sim state 39 ticks old is ignored";
}

}  // namespace
}  // namespace usar::intervention
