#include "intervention/core/input_backlog.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace usar::intervention {
namespace {

FrameInput frame(const std::string& robot, Tick tick) {
  FrameInput f;
  f.robot_id = robot;
  f.tick = tick;
  return f;
}

StatusInput status(const std::string& robot, const std::string& writer, Tick tick) {
  StatusInput s;
  s.robot_id = robot;
  s.writer = writer;
  s.tick = tick;
  return s;
}

RegistryInput record(std::uint32_t victim_id) {
  RegistryInput r;
  r.victim_id = victim_id;
  return r;
}

AlertCommandInput ack(const std::string& id) {
  AlertCommandInput c;
  c.command_id = id;
  c.action = AlertAction::kAcknowledge;
  return c;
}

// "kind:robot:tick" of each input, to compare batches in order.
std::vector<std::string> describe(const std::vector<Input>& batch) {
  std::vector<std::string> out;
  for (const Input& in : batch)
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, FrameInput>) out.push_back("frame:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, StatusInput>)
            out.push_back("status:" + v.robot_id + "/" + v.writer + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, CommandInput>) out.push_back("cmd:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, ClockInput>) out.push_back("clock:" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, AlertCommandInput>) out.push_back("ack:" + v.command_id);
          else if constexpr (std::is_same_v<T, RegistryInput>) out.push_back("registry:" + std::to_string(v.victim_id));
          else out.push_back("other");
        },
        in);
  return out;
}

TEST(InputBacklog, ABatchAtOrUnderTheLimitIsUntouched) {
  std::vector<Input> batch{frame("robot_1", 1), frame("robot_1", 2), frame("robot_1", 3)};
  const auto before = describe(batch);
  EXPECT_EQ(conflate_backlog(batch, 3).dropped, 0u);
  EXPECT_EQ(describe(batch), before);
  EXPECT_EQ(conflate_backlog(batch, 0).dropped, 0u) << "limit 0: never conflate";
  EXPECT_EQ(describe(batch), before);
}

TEST(InputBacklog, OverTheLimitOnlyTheNewestPeriodicInputOfEachRobotAndKindIsKeptInOrder) {
  CommandInput c1;
  c1.robot_id = "robot_1";
  c1.tick = 1;
  CommandInput c2 = c1;
  c2.tick = 2;
  ClockInput k1, k2;
  k1.tick = 1;
  k2.tick = 2;
  const RegistryInput r = record(7);
  std::vector<Input> batch;
  for (Input in : {Input(frame("robot_1", 1)), Input(k1), Input(status("robot_1", "w1", 1)), Input(frame("robot_2", 1)),
                   Input(c1), Input(ack("a-1")), Input(frame("robot_1", 2)), Input(r), Input(status("robot_1", "w1", 2)),
                   Input(status("robot_1", "w2", 1)), Input(c2), Input(k2), Input(frame("robot_2", 2)), Input(ack("a-2"))})
    batch.push_back(std::move(in));
  const BacklogConflation c = conflate_backlog(batch, 4);
  EXPECT_EQ(describe(batch), (std::vector<std::string>{"ack:a-1", "frame:robot_1:2", "registry:7", "status:robot_1/w1:2",
                                                       "status:robot_1/w2:1", "cmd:robot_1:2", "clock:2",
                                                       "frame:robot_2:2", "ack:a-2"}));
  EXPECT_EQ(c.dropped, 5u);
  EXPECT_EQ(c.kept, 9u);
}

TEST(InputBacklog, OperatorCommandsAndRegistryRecordsAreNeverDropped) {
  std::vector<Input> batch;
  batch.reserve(100);
  for (int i = 0; i < 50; ++i) batch.push_back(ack("a-" + std::to_string(i)));
  // The same record again and again: each is a decision, none supersedes another here.
  for (int i = 0; i < 50; ++i) std::get<RegistryInput>(batch.emplace_back(std::in_place_type<RegistryInput>)).victim_id = 3;
  EXPECT_EQ(conflate_backlog(batch, 10).dropped, 0u);
  EXPECT_EQ(batch.size(), 100u);
}

TEST(InputBacklog, ALaggingFleetsBacklogShrinksToAboutOneInputPerRobotAndKind) {
  // 50 robots, 40 s behind at 10 Hz: 20,000 frames and 20,000 statuses.
  std::vector<Input> batch;
  for (Tick t = 1; t <= 400; ++t)
    for (int r = 1; r <= 50; ++r) {
      batch.push_back(frame("robot_" + std::to_string(r), t));
      batch.push_back(status("robot_" + std::to_string(r), "w", t));
    }
  const BacklogConflation c = conflate_backlog(batch, 1000);
  EXPECT_EQ(c.kept, 100u);
  EXPECT_EQ(c.dropped, 39900u);
  for (const Input& in : batch) {
    if (const auto* f = std::get_if<FrameInput>(&in)) {
      EXPECT_EQ(f->tick, 400u);
    } else if (const auto* s = std::get_if<StatusInput>(&in)) {
      EXPECT_EQ(s->tick, 400u);
    }
  }
}

}  // namespace
}  // namespace usar::intervention
