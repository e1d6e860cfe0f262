// operator_neglect recogniser: escalating an open alert nobody attends to.
#include <gtest/gtest.h>

#include "intervention/core/recognisers/operator_neglect.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

using test::config_of;
using test::Sequence;

struct World {
  PerceptionMemory memory{"robot_1"};
  SharedKnowledge shared;
  World(ControlMode mode, double input_age, double alert_age_s, double now_s = 100) {
    Sequence s;
    s.repeat(static_cast<int>(now_s * 10) + 1, {0.0, 0.0}, {0.0, 0.0});
    for (const auto& c : s.cycles()) memory.push(c);
    shared.now = memory.newest().stamp;
    ControllerLink& l = memory.controller;
    l.has_status = true;
    l.mode = mode;
    l.operator_input_age = input_age;
    l.last_status_stamp = shared.now;
    memory.open_alerts.push_back({7, "stuck", "stuck", Severity::kWarning, shared.now - SimTime::from_seconds(alert_age_s), false});
  }
};

Verdict evaluate(const World& w) {
  return make_recogniser(config_of("operator_neglect"))->evaluate(w.memory, w.shared);
}

TEST(OperatorNeglect, AnOpenAlertInTeleoperatedOrWeightedModeWithoutInputIsEscalated) {
  for (ControlMode mode : {ControlMode::kTeleoperated, ControlMode::kWeighted}) {
    const Verdict v = evaluate(World(mode, -1.0, 40));
    EXPECT_TRUE(v.active) << control_mode_name(mode);
    EXPECT_EQ(v.escalate, (std::vector<std::uint64_t>{7}));
    EXPECT_NE(v.message.find("waited 40 s"), std::string::npos) << v.message;
  }
  EXPECT_TRUE(evaluate(World(ControlMode::kTeleoperated, 35.0, 60)).active) << "last input 35 s ago";
}

TEST(OperatorNeglect, NearMissesAreQuiet) {
  EXPECT_FALSE(evaluate(World(ControlMode::kAutonomous, -1.0, 40)).active) << "autonomous: it needs no input";
  EXPECT_FALSE(evaluate(World(ControlMode::kBehaviourSwitching, -1.0, 40)).active);
  EXPECT_FALSE(evaluate(World(ControlMode::kWeighted, 10.0, 40)).active) << "input 10 s ago";
  EXPECT_FALSE(evaluate(World(ControlMode::kWeighted, -1.0, 20)).active) << "alert open for only 20 s";
  World offline(ControlMode::kWeighted, -1.0, 40);
  offline.memory.controller.alive = false;
  EXPECT_FALSE(evaluate(offline).active) << "an offline controller reports no mode: the offline alert covers it";
  World none(ControlMode::kWeighted, -1.0, 40);
  none.memory.open_alerts.clear();
  EXPECT_FALSE(evaluate(none).active) << "no open alert";
  World bad(ControlMode::kWeighted, NAN, 40);
  EXPECT_TRUE(evaluate(bad).active) << "a NaN input age counts as no input";
}

TEST(OperatorNeglect, EscalatesOnceUpToItsSeverity) {
  AlertManager m;
  std::vector<AlertEvent> ev;
  RecogniserConfig stuck = config_of("stuck");
  const Verdict on = test::verdict(true, "stuck");
  m.update("robot_1", stuck, RecogniserEffect::kRaise, on, 1, SimTime::from_seconds(0.1), ev);
  m.update("robot_1", stuck, RecogniserEffect::kRaise, on, 2, SimTime::from_seconds(0.2), ev);
  m.update("robot_1", stuck, RecogniserEffect::kRaise, on, 3, SimTime::from_seconds(0.3), ev);
  ASSERT_EQ(ev.size(), 1u);
  const std::uint64_t id = ev[0].alert.id;
  RecogniserConfig neglect = config_of("operator_neglect");
  Verdict escalate = test::verdict(true, "robot_1 is in weighted mode and has waited 31 s for the operator", {{"waiting_s", 31}}, {id});
  for (Tick t = 4; t < 10; ++t)
    m.update("robot_1", neglect, RecogniserEffect::kEscalate, escalate, t, SimTime::from_seconds(t * 0.1), ev);
  ASSERT_EQ(ev.size(), 2u) << "escalated once, not every cycle";
  EXPECT_EQ(ev[1].kind, AlertEventKind::kEscalated);
  EXPECT_EQ(ev[1].alert.severity, Severity::kCritical);
  EXPECT_EQ(ev[1].alert.escalations, 1u);
  EXPECT_NE(ev[1].alert.message.find("ESCALATED to critical"), std::string::npos);
  EXPECT_EQ(m.find(id)->state, AlertState::kRaised) << "still open";
  // A neglect recogniser capped at warning cannot escalate a warning.
  AlertManager capped;
  std::vector<AlertEvent> ev2;
  for (Tick t = 1; t <= 3; ++t) capped.update("robot_1", stuck, RecogniserEffect::kRaise, on, t, SimTime{}, ev2);
  neglect.severity = Severity::kWarning;
  escalate.escalate = {ev2[0].alert.id};
  capped.update("robot_1", neglect, RecogniserEffect::kEscalate, escalate, 5, SimTime{}, ev2);
  EXPECT_EQ(ev2.size(), 1u);
}

}  // namespace
}  // namespace usar::intervention
