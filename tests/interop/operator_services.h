#pragma once

#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>

#include <string>
#include <vector>

#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar::testing {

/// What an external operator client needs running, on this test's domain: the sim, robot_1's
/// controller and the bridge (processes named `<prefix>_sim`, ...), and an observer participant.
class OperatorServices {
 public:
  explicit OperatorServices(const std::string& prefix)
      : sim_(prefix + "_sim", "usar_sim", args({})),
        controller_(prefix + "_controller", "usar_controller", args({"--robots", "robot_1"})),
        bridge_(prefix + "_bridge", "usar_bridge", args({})),
        profile_(load_profile("default")),
        observer_(profile_.dds, profile_.qos, profile_.time_scale(), prefix + "_observer") {}

  /// Waits until robot_1's controller has published its behaviours (as a console would wait) and
  /// the bridge has read them: it names them in a refusal (before, it says "has not published
  /// its behaviours yet"), so a gain change can be validated. False at the deadline.
  bool ready() {
    namespace msg = usar_msgs::msg::dds_;
    Latest<msg::BehaviourSet_PubSubType> behaviours(observer_, dds::topic::kBehaviours,
                                                     [](const msg::BehaviourSet_& b) { return b.robot_id(); });
    if (!wait_until([&] { return behaviours.has("robot_1"); }, kEventDeadline)) return false;
    dds::Writer<msg::BehaviourCommand_PubSubType> behaviour(observer_, dds::topic::kOpBehaviour);
    All<msg::CommandReply_PubSubType> replies(observer_, dds::topic::kOpReplies);
    msg::BehaviourCommand_ b;
    b.operator_id("operator-services");
    b.robot_id("robot_1");
    b.action(msg::BEHAVIOUR_SWITCH);
    b.behaviour("sprint");
    return wait_until(
        [&] {
          const auto r = request(replies, [&](const std::string& id) {
            b.command_id(id);
            behaviour.write(b);
          });
          return r && r->reason().find("has no behaviour 'sprint'") != std::string::npos;
        },
        kEventDeadline);
  }
  /// The bridge's and the controller's logs, for a failure message.
  std::string logs() const {
    return "--- bridge ---\n" + bridge_.output() + "\n--- controller ---\n" + controller_.output();
  }

 private:
  static std::vector<std::string> args(std::vector<std::string> extra) {
    std::vector<std::string> a{"--profile", "default"};
    for (const auto& o : port_overrides()) a.push_back(o);
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  Process sim_, controller_, bridge_;
  Profile profile_;
  dds::Participant observer_;
};

}  // namespace usar::testing
