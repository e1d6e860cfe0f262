#include "trials/core/operator_model.h"

#include <gtest/gtest.h>

namespace usar::trials {
namespace {

using namespace bridge;

OperatorView view(double t, std::vector<RobotView> robots) {
  OperatorView v;
  v.now = SimTime::from_seconds(t);
  v.robots = std::move(robots);
  return v;
}

template <class T>
int count(const std::vector<OperatorCommand>& cs) {
  int n = 0;
  for (const auto& c : cs) n += std::holds_alternative<T>(c) ? 1 : 0;
  return n;
}

TEST(SimulatedOperator, TeleoperationSendsWaypointsToAFrontierAfterTheReactionDelay) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.reaction_delay_s = 2.0;
  SimulatedOperator op(p, {"robot_1", "robot_2"});
  RobotView r{"robot_1", Pose2D{5, 5, 0}, {}, true};
  auto first = op.decide(view(0, {r, {"robot_2", Pose2D{15, 15, 0}, {}, true}}));
  ASSERT_EQ(count<SelectCommand>(first), 1) << "attends a robot first";
  EXPECT_EQ(count<WaypointCommand>(first), 0) << "needs time to take in the view";
  auto later = op.decide(view(2.5, {r, {"robot_2", Pose2D{15, 15, 0}, {}, true}}));
  ASSERT_GT(count<WaypointCommand>(later), 0);
  for (const auto& c : later) {
    const auto* w = std::get_if<WaypointCommand>(&c);
    if (!w) continue;
    EXPECT_EQ(w->h.robot_id, "robot_1");
    EXPECT_EQ(w->points.size(), 1u) << "one click per waypoint";
    EXPECT_LT((w->points[0] - Vec2(5, 5)).norm(), 8.0);
  }
}

TEST(SimulatedOperator, RespectsTheInteractionCeiling) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.max_interactions_per_minute = 4;
  p.reaction_delay_s = 0;
  p.dwell_s = 0.5;
  SimulatedOperator op(p, {"robot_1", "robot_2", "robot_3"});
  int total = 0;
  for (int i = 0; i < 60; ++i) {
    std::vector<RobotView> robots{{"robot_1", Pose2D{3, 3, 0}, {}, true},
                                  {"robot_2", Pose2D{10, 10, 0}, {}, true},
                                  {"robot_3", Pose2D{17, 17, 0}, {}, true}};
    total += static_cast<int>(op.decide(view(i * 1.0, robots)).size());
  }
  EXPECT_LE(total, 4) << "at most 4 commands in the first minute";
  EXPECT_GE(total, 3);
}

TEST(SimulatedOperator, BlendingAnswersTheMostSevereNoticedAlertAndAcknowledgesIt) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 1.0;
  SimulatedOperator op(p, {"robot_1", "robot_2"});
  std::vector<RobotView> robots{{"robot_1", Pose2D{5, 5, 0}, {}, true}, {"robot_2", Pose2D{12, 12, 0}, {}, true}};
  auto v = view(0, robots);
  op.decide(v);  // attends robot_1 by default
  v = view(5, robots);
  v.open_alerts = {{7, "robot_2", "stuck", 1, false}, {8, "robot_1", "victim_spotted", 0, false}};
  auto noticed = op.decide(v);
  EXPECT_EQ(count<SelectCommand>(noticed), 0) << "not noticed yet (reaction delay)";
  v.now = SimTime::from_seconds(6.5);
  auto act = op.decide(v);
  ASSERT_EQ(count<SelectCommand>(act), 1);
  EXPECT_EQ(op.attended(), "robot_2") << "the warning beats the info";
  v.now = SimTime::from_seconds(8);
  auto answer = op.decide(v);
  EXPECT_GT(count<WaypointCommand>(answer), 0) << "an escape route";
  ASSERT_EQ(count<AlertCommand>(answer), 1);
  for (const auto& c : answer) {
    if (auto* a = std::get_if<AlertCommand>(&c)) {
      EXPECT_EQ(a->alert_id, 7u);
    }
  }
  v.now = SimTime::from_seconds(9);
  EXPECT_EQ(count<AlertCommand>(op.decide(v)), 0) << "an alert is answered once";
}

TEST(SimulatedOperator, LabelsWhatItCanTellApartWithinThreeMetres) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  SimulatedOperator op(p, {"robot_1"});
  RobotView r{"robot_1", Pose2D{5, 5, 0}, {}, true};
  auto v = view(0, {r});
  op.decide(v);
  v = view(1, {r});
  v.victims = {{1, Vec2(7, 5), VictimLabel::kUnknown}, {2, Vec2(5, 9), VictimLabel::kUnknown}};
  v.attended_blobs = {Blob{BlobColour::kGreen, 0.0, 2.0, 0.1, 0.1}, Blob{BlobColour::kAmbiguous, kPi / 2, 4.0, 0.1, 0.1}};
  auto out = op.decide(v);
  ASSERT_EQ(count<LabelCommand>(out), 1);
  for (const auto& c : out)
    if (auto* l = std::get_if<LabelCommand>(&c)) {
      EXPECT_EQ(l->victim_id, 1u);
      EXPECT_EQ(l->label, VictimLabel::kReal);
    }
  EXPECT_EQ(count<LabelCommand>(op.decide(v)), 0) << "labelled once";
}

TEST(SimulatedOperator, IsDeterministicForASeed) {
  auto run = [](std::uint64_t seed) {
    OperatorProfile p;
    p.policy = Policy::kTeleoperated;
    p.seed = seed;
    p.reaction_delay_s = 0;
    SimulatedOperator op(p, {"robot_1"});
    std::vector<double> xs;
    for (int i = 0; i < 5; ++i)
      for (const auto& c : op.decide(view(i, {{"robot_1", Pose2D{5, 5, 0}, {}, true}})))
        if (auto* w = std::get_if<WaypointCommand>(&c)) xs.push_back(w->points[0].x());
    return xs;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5)) << "click imprecision depends on the seed";
}

}  // namespace
}  // namespace usar::trials
