// HeldReplies: a reply that acknowledges a change of a robot's operator state waits until that
// state is on disk; replies that change nothing go at once unless the robot has replies held;
// each robot's replies keep their order; robots do not wait for each other.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "robot_controller/core/held_replies.h"

namespace usar::controller {
namespace {

HeldReply reply(const std::string& id, const std::string& robot, std::uint64_t revision, bool accepted = true) {
  HeldReply r;
  r.command_id = id;
  r.operator_id = "op";
  r.kind = "mode";
  r.robot_id = robot;
  r.result = accepted ? CommandResult::ok() : CommandResult::refused("no");
  r.revision = revision;
  return r;
}

std::vector<std::string> ids(const std::vector<HeldReply>& v) {
  std::vector<std::string> out;
  for (const auto& r : v) out.push_back(r.command_id);
  return out;
}

TEST(HeldReplies, AChangeWaitsForItsRevisionOnDisk) {
  HeldReplies h;
  std::map<std::string, std::uint64_t> disk{{"robot_1", 4}};
  auto settled = [&](const std::string& id) { return disk[id]; };
  EXPECT_FALSE(h.offer(reply("c1", "robot_1", 5), true, disk["robot_1"]));
  EXPECT_TRUE(h.release(settled).empty()) << "released before revision 5 was written";
  disk["robot_1"] = 5;
  EXPECT_EQ(ids(h.release(settled)), std::vector<std::string>{"c1"});
  EXPECT_EQ(h.size(), 0u);
}

TEST(HeldReplies, NoChangeOrAlreadyOnDiskGoesAtOnce) {
  HeldReplies h;
  EXPECT_TRUE(h.offer(reply("refused", "robot_1", 3, false), false, 3));
  EXPECT_TRUE(h.offer(reply("no-op", "robot_1", 3), false, 3));
  EXPECT_TRUE(h.offer(reply("written", "robot_1", 3), true, 3)) << "state files off report everything settled";
  EXPECT_EQ(h.size(), 0u);
}

TEST(HeldReplies, ARobotsRepliesKeepTheirOrderBehindAHeldOne) {
  HeldReplies h;
  std::map<std::string, std::uint64_t> disk{{"robot_1", 1}, {"robot_2", 1}};
  auto settled = [&](const std::string& id) { return disk[id]; };
  EXPECT_FALSE(h.offer(reply("a", "robot_1", 2), true, 1));
  EXPECT_FALSE(h.offer(reply("b-refused", "robot_1", 2, false), false, 1)) << "would overtake 'a'";
  EXPECT_TRUE(h.offer(reply("other-robot", "robot_2", 1, false), false, 1)) << "robot_2 waits for nobody";
  EXPECT_FALSE(h.offer(reply("c", "robot_1", 3), true, 1));
  disk["robot_1"] = 2;
  EXPECT_EQ(ids(h.release(settled)), (std::vector<std::string>{"a", "b-refused"}));
  disk["robot_1"] = 3;
  EXPECT_EQ(ids(h.release(settled)), std::vector<std::string>{"c"});
  EXPECT_TRUE(h.offer(reply("d-refused", "robot_1", 3, false), false, 3)) << "nothing held any more";
}

TEST(HeldReplies, RobotsAreReleasedIndependently) {
  HeldReplies h;
  std::map<std::string, std::uint64_t> disk{{"robot_1", 0}, {"robot_2", 0}};
  auto settled = [&](const std::string& id) { return disk[id]; };
  EXPECT_FALSE(h.offer(reply("r1", "robot_1", 1), true, 0));
  EXPECT_FALSE(h.offer(reply("r2", "robot_2", 1), true, 0));
  disk["robot_2"] = 1;
  EXPECT_EQ(ids(h.release(settled)), std::vector<std::string>{"r2"});
  EXPECT_EQ(h.size(), 1u);
}

}  // namespace
}  // namespace usar::controller
