// An external operator tool that knows only the IDL and docs/operator-api.md (a Fast DDS program
// that does not use this project's DDS layer) drives the operator API and gets every verdict, and
// a replies reader that matches after its replies were written still gets them (issue 21, item 8).
#include <gtest/gtest.h>
#include <usar_idl/operatorPubSubTypes.h>

#include <cmath>
#include <limits>

#include "system/profile/profile.h"
#include "tests/interop/operator_services.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::Process;
using namespace std::chrono_literals;

std::vector<std::string> service_args() {
  std::vector<std::string> a{"--profile", "default"};
  for (const auto& o : testing::port_overrides()) a.push_back(o);
  return a;
}

TEST(FastDdsOperatorTool, DrivesTheOperatorApiWithOneWritePerCommandAndGetsEveryVerdict) {
  testing::OperatorServices services("fdds_op");
  ASSERT_TRUE(services.ready()) << services.logs();
  Process tool("fdds_operator", "fastdds_operator_peer", {"operator-api", "robot_1", "40"});
  const int rc = tool.wait(60s);
  const std::string out = tool.output();
  EXPECT_EQ(rc, 0) << out << "\n" << services.logs();
  EXPECT_NE(out.find("reply fdds-wp-1: accepted"), std::string::npos) << out;
  EXPECT_NE(out.find("reply fdds-gain-1: accepted"), std::string::npos) << out;
  EXPECT_NE(out.find("reply fdds-bad-1: rejected: forward = nan is not a finite number"), std::string::npos) << out;
}

// The failure of issue 21 item 8 made deterministic: the replies are written (the observer has
// them) before the tool's reader exists. A durable reader gets them; the volatile control reader,
// made the same way, gets the reply to its own later probe but none of the earlier ones.
TEST(FastDdsOperatorTool, AReplyReaderThatMatchesAfterTheRepliesWereWrittenStillGetsThem) {
  Process bridge("fdds_late_bridge", "usar_bridge", service_args());
  const Profile profile = load_profile("default");
  dds::Participant observer(profile.dds, profile.qos, profile.time_scale(), "fdds_late_observer");
  dds::Writer<msg::JoystickCommand_PubSubType> joystick(observer, dds::topic::kOpJoystick);
  All<msg::CommandReply_PubSubType> replies(observer, dds::topic::kOpReplies);
  msg::JoystickCommand_ j;
  j.operator_id("late-op");
  j.robot_id("robot_1");
  j.forward(std::numeric_limits<double>::quiet_NaN());
  // The reply path works (a probe is answered), then three commands whose replies all arrive here.
  ASSERT_TRUE(testing::request(replies, [&](const std::string& id) {
    j.command_id(id);
    joystick.write(j);
  })) << bridge.output();
  const std::vector<std::string> ids{"late-1", "late-2", "late-3"};
  for (const auto& id : ids) {
    j.command_id(id);
    ASSERT_TRUE(joystick.write(j));
  }
  for (const auto& id : ids)
    ASSERT_TRUE(replies.wait_for([&](const msg::CommandReply_& r) { return r.command_id() == id; }))
        << id << "\n" << bridge.output();

  Process durable("fdds_late_durable", "fastdds_operator_peer",
                  {"late-reader", "late-op", "30", "durable", "late-1", "late-2", "late-3"});
  ASSERT_EQ(durable.wait(45s), 0) << durable.output();
  for (const auto& id : ids)
    EXPECT_NE(durable.output().find("late reader got " + id), std::string::npos) << durable.output();

  Process control("fdds_late_volatile", "fastdds_operator_peer",
                  {"late-reader", "late-op", "30", "volatile", "late-1", "late-2", "late-3"});
  ASSERT_EQ(control.wait(45s), 0) << "the volatile reader's own probe is answered\n" << control.output();
  EXPECT_EQ(control.output().find("late reader got"), std::string::npos)
      << "a volatile reader never gets replies written before it matched\n" << control.output();
}

}  // namespace
}  // namespace usar
