// controller_offline recogniser: liveliness, clock lag, never reported.
#include <gtest/gtest.h>

#include "intervention/core/recognisers/controller_offline.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

using test::config_of;
using test::replay;
using test::Sequence;

std::vector<MemoryCycle> parked(int n) {
  Sequence s;
  s.repeat(n, {0.0, 0.0}, {0.0, 0.0});
  return s.cycles();
}

TEST(ControllerOffline, LostLivelinessRaisesAtOnceAndRegainedClears) {
  const auto r = replay(config_of("controller_offline"), parked(40), 5, [](std::size_t i, PerceptionMemory& m, SharedKnowledge&) {
    ControllerLink& l = m.controller;
    l.has_status = true;
    l.writer = "w1";
    if (i < 10 || i >= 20) {
      l.alive = true;
      l.last_status_tick = m.newest().tick;
    } else {
      if (l.alive) l.lost_at = m.newest().stamp;
      l.alive = false;
    }
  });
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  const Alert& a = r.of(AlertEventKind::kRaised)[0]->alert;
  EXPECT_EQ(a.raised_tick, 10u) << "raise_after_cycles = 1";
  EXPECT_EQ(a.severity, Severity::kCritical);
  EXPECT_NE(a.message.find("liveliness lapsed"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("usar_controller --robots robot_1"), std::string::npos) << a.message;
  ASSERT_EQ(r.of(AlertEventKind::kResolved).size(), 1u);
  EXPECT_NEAR(r.of(AlertEventKind::kResolved)[0]->at.seconds(), 2.4, 1e-9) << "5 cycles after it came back";
}

TEST(ControllerOffline, AControllerThatStoppedAnsweringTheClockIsOfflineBeyondTheLag) {
  // Status frozen at tick 5; liveliness still asserted (e.g. its tick loop hangs).
  const auto answering_until = [](Tick last) {
    return [last](std::size_t, PerceptionMemory& m, SharedKnowledge&) {
      m.controller.has_status = true;
      m.controller.last_status_tick = std::min<Tick>(m.newest().tick, last);
    };
  };
  const auto r = replay(config_of("controller_offline"), parked(40), 5, answering_until(5));
  EXPECT_EQ(r.first_active(), 26) << "more than 20 ticks behind";
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  EXPECT_NE(r.of(AlertEventKind::kRaised)[0]->alert.message.find("stopped answering the clock"), std::string::npos);
  EXPECT_EQ(replay(config_of("controller_offline"), parked(25), 5, answering_until(5)).active_count(), 0)
      << "20 ticks behind is within the lag";
}

TEST(ControllerOffline, InLockstepATickLagIsTheServicesBacklogNotAnOfflineController) {
  // The same frozen answers, but the clock is in lockstep: the sim cannot have
  // run ahead of the controller, so the lag is in what this service has read.
  const auto r = replay(config_of("controller_offline"), parked(40), 5, [](std::size_t, PerceptionMemory& m, SharedKnowledge& s) {
    s.lockstep = true;
    m.controller.has_status = true;
    m.controller.alive = true;
    m.controller.last_status_tick = std::min<Tick>(m.newest().tick, 5);
  });
  EXPECT_EQ(r.active_count(), 0);
  // A lapsed liveliness still counts in lockstep.
  const auto dead = replay(config_of("controller_offline"), parked(40), 5, [](std::size_t i, PerceptionMemory& m, SharedKnowledge& s) {
    s.lockstep = true;
    ControllerLink& l = m.controller;
    l.has_status = true;
    l.writer = "w1";
    if (i < 10) {
      l.alive = true;
      l.last_status_tick = m.newest().tick;
    } else {
      if (l.alive) l.lost_at = m.newest().stamp;
      l.alive = false;
    }
  });
  EXPECT_EQ(dead.of(AlertEventKind::kRaised).size(), 1u);
}

TEST(ControllerOffline, CommandsAloneCountAsAnswers) {
  const auto r = replay(config_of("controller_offline"), parked(200), 5, [](std::size_t, PerceptionMemory& m, SharedKnowledge&) {
    m.controller.has_command = true;
    m.controller.last_command_tick = m.newest().tick;
  });
  EXPECT_EQ(r.active_count(), 0);
}

TEST(ControllerOffline, ARobotNoControllerEverReportedForIsOfflineAfterTheGrace) {
  const auto r = replay(config_of("controller_offline"), parked(120));
  EXPECT_EQ(r.first_active(), 101) << "more than startup_grace_s = 10 s";
  EXPECT_NE(r.of(AlertEventKind::kRaised)[0]->alert.message.find("no controller has reported"), std::string::npos);
}

}  // namespace
}  // namespace usar::intervention
