// The lockstep tick sequencer: the service gets its inputs in tick order, whatever order DDS
// delivered them in.
#include "intervention/core/tick_sequencer.h"

#include <gtest/gtest.h>

namespace usar::intervention {
namespace {

FrameInput frame(const std::string& robot, Tick t) {
  FrameInput f;
  f.robot_id = robot;
  f.tick = t;
  f.stamp = tick_start(t, 0.1);
  return f;
}
CommandInput command(const std::string& robot, Tick t) { return {robot, t, Velocity{0.1, 0.0}}; }
StatusInput status(const std::string& robot, Tick t) {
  StatusInput s;
  s.robot_id = robot;
  s.tick = t;
  return s;
}
CandidatesInput candidates(const std::string& robot, Tick t) { return {robot, t, {}}; }
SimStateInput state(const std::string& robot, Tick t) {
  SimStateInput s;
  s.robot_id = robot;
  s.tick = t;
  return s;
}

/// "kind:robot:tick" of each input, in order.
std::vector<std::string> names(const std::vector<Input>& in) {
  std::vector<std::string> out;
  for (const auto& i : in)
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, FrameInput>) out.push_back("frame:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, CommandInput>) out.push_back("command:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, StatusInput>) out.push_back("status:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, CandidatesInput>) out.push_back("candidates:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, SimStateInput>) out.push_back("state:" + v.robot_id + ":" + std::to_string(v.tick));
          else if constexpr (std::is_same_v<T, RegistryInput>) out.push_back("registry:" + std::to_string(v.victim_id));
          else if constexpr (std::is_same_v<T, ClockInput>) out.push_back("clock:" + std::to_string(v.tick));
          else out.push_back("other");
        },
        i);
  return out;
}

/// Every input robot `robot` sends for tick `t` (status, candidates and state on even ticks:
/// periods() publishes them every 2).
void hold_tick(TickSequencer& s, const std::string& robot, Tick t) {
  s.hold(frame(robot, t));
  if (t % 2 == 0) {
    s.hold(state(robot, t));
    s.hold(status(robot, t));
    s.hold(candidates(robot, t));
  }
  s.hold(command(robot, t));
}

TickSequencer::Periods periods() {
  TickSequencer::Periods p;
  p.status_every = 2;
  p.candidates_every = 2;
  p.state_every = 2;
  p.registry_delay = 3;
  return p;
}

TEST(TickSequencer, ReleasesATickOnceTheTeamsInputsOfItAreHereInOneOrder) {
  TickSequencer s(periods());
  std::vector<Input> out;
  EXPECT_TRUE(s.hold(command("r2", 0)));
  EXPECT_TRUE(s.hold(frame("r2", 0)));
  EXPECT_FALSE(s.release(out)) << "no team yet";
  s.set_team({"r2", "r1"});
  EXPECT_FALSE(s.release(out));
  EXPECT_NE(s.missing().find("r1 frame"), std::string::npos) << s.missing();
  // r1's inputs in another order than r2's, and a later tick's before this one's.
  EXPECT_TRUE(s.hold(frame("r1", 1)));
  EXPECT_TRUE(s.hold(status("r1", 0)));
  EXPECT_TRUE(s.hold(command("r1", 0)));
  EXPECT_TRUE(s.hold(candidates("r2", 0)));
  EXPECT_TRUE(s.hold(frame("r1", 0)));
  EXPECT_TRUE(s.hold(state("r1", 0)));
  EXPECT_TRUE(s.hold(candidates("r1", 0)));
  EXPECT_TRUE(s.hold(state("r2", 0)));
  EXPECT_FALSE(s.release(out));
  EXPECT_EQ(s.missing(), "tick 0: r2 status");
  EXPECT_TRUE(s.hold(status("r2", 0)));
  ASSERT_TRUE(s.release(out));
  EXPECT_EQ(names(out), (std::vector<std::string>{"frame:r1:0", "state:r1:0", "status:r1:0", "candidates:r1:0", "command:r1:0",
                                                  "frame:r2:0", "state:r2:0", "status:r2:0", "candidates:r2:0",
                                                  "command:r2:0"}));
  out.clear();
  // Tick 1 is not a status, candidates or state tick: frames and commands make it complete.
  EXPECT_TRUE(s.hold(command("r1", 1)));
  EXPECT_TRUE(s.hold(frame("r2", 1)));
  EXPECT_FALSE(s.release(out));
  EXPECT_TRUE(s.hold(command("r2", 1)));
  ASSERT_TRUE(s.release(out));
  EXPECT_EQ(names(out), (std::vector<std::string>{"frame:r1:1", "command:r1:1", "frame:r2:1", "command:r2:1"}));
  EXPECT_EQ(s.next_tick(), 2u);
  EXPECT_TRUE(s.hold(frame("r1", 0))) << "a repeat of a released tick is dropped";
  EXPECT_TRUE(s.hold(status("r1", 0)));
  EXPECT_EQ(s.late(), 0u) << "and is not late";
  out.clear();
  // A repeat before its tick is released replaces what came: one of each goes to the service.
  hold_tick(s, "r1", 2);
  hold_tick(s, "r1", 2);
  hold_tick(s, "r2", 2);
  ASSERT_TRUE(s.release(out));
  EXPECT_EQ(out.size(), 10u);
  EXPECT_FALSE(s.hold(AlertCommandInput{})) << "no tick: not held";
}

TEST(TickSequencer, RegistryEntriesApplyAFixedDelayAfterTheirDecisionOnceTheRegistryIsDecided) {
  TickSequencer s(periods());
  s.set_team({"r1"});
  std::vector<Input> out;
  auto tick = [&](Tick t) { hold_tick(s, "r1", t); };
  RegistryInput a;
  a.victim_id = 7;
  a.decided = 1;
  a.sequence = 5;
  RegistryInput b = a;
  b.victim_id = 3;
  b.sequence = 6;
  s.registry().on_progress(1, 6);
  EXPECT_TRUE(s.hold(a));
  for (Tick t = 0; t < 4; ++t) tick(t);
  EXPECT_TRUE(s.release(out));  // 0
  EXPECT_TRUE(s.release(out));  // 1
  EXPECT_TRUE(s.release(out));  // 2
  out.clear();
  EXPECT_FALSE(s.release(out)) << "tick 3 needs the registry decided through 0: record 6 is on its way";
  EXPECT_NE(s.missing().find("victim registry through tick 0"), std::string::npos) << s.missing();
  EXPECT_TRUE(s.hold(b));
  ASSERT_TRUE(s.release(out));
  EXPECT_EQ(names(out), (std::vector<std::string>{"frame:r1:3", "command:r1:3"}));
  out.clear();
  tick(4);
  ASSERT_TRUE(s.release(out));
  EXPECT_EQ(names(out), (std::vector<std::string>{"registry:3", "registry:7", "frame:r1:4", "state:r1:4", "status:r1:4",
                                                  "candidates:r1:4", "command:r1:4"}))
      << "due at 1 + 3: before the robots' inputs, by victim id";
  RegistryInput old = a;
  old.decided = 0;
  EXPECT_FALSE(s.hold(old)) << "due at 3, already past: applied at once";
  EXPECT_EQ(s.late(), 1u);
}

TEST(TickSequencer, AForcedTickGoesAsItIsAndWhatComesForItLaterIsLate) {
  TickSequencer s(periods());
  s.set_team({"r1", "r2"});
  std::vector<Input> out;
  s.hold(frame("r1", 1));
  s.hold(command("r1", 1));
  s.hold(frame("r2", 1));
  s.hold(command("r2", 1));
  s.hold(frame("r1", 0));
  EXPECT_TRUE(s.holding());
  EXPECT_FALSE(s.release(out));
  ASSERT_TRUE(s.release(out, true));
  EXPECT_EQ(s.forced(), 1u);
  EXPECT_EQ(names(out), (std::vector<std::string>{"frame:r1:0"}));
  out.clear();
  ASSERT_TRUE(s.release(out)) << "tick 1 is complete";
  EXPECT_FALSE(s.hold(command("r1", 0)));
  EXPECT_EQ(s.late(), 1u);
  EXPECT_FALSE(s.holding());
}

}  // namespace
}  // namespace usar::intervention
