#include "recorder/node/dds_types.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/geometry_msgsPubSubTypes.h>
#include <usar_idl/launchPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/nav_msgsPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/rosgraph_msgsPubSubTypes.h>
#include <usar_idl/sensor_msgsPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/tf2_msgsPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/topics.h"

namespace usar::recorder {
namespace {

namespace msg = usar_msgs::msg::dds_;

/// Samples a reader or writer may hold per instance beyond its role's depth.
constexpr int kDeepHistory = 256;

QosRole deep(const dds::Participant& p, const std::string& topic) {
  QosRole r = p.roles().get(dds::Participant::info(topic).role);
  r.history_depth = std::max(r.history_depth, kDeepHistory);
  return r;
}

std::string guid_of(const eprosima::fastdds::dds::SampleInfo& info) {
  std::ostringstream s;
  s << info.sample_identity.writer_guid();
  return s.str();
}

template <class PubSubT>
class TapOf final : public Tap {
 public:
  TapOf(dds::Participant& p, const std::string& topic, OnReceived on_change) : topic_(topic) {
    using R = dds::Reader<dds::RawCdr<PubSubT>>;
    typename R::Options o;
    o.role = deep(p, topic);
    o.on_sample = [this, cb = on_change](const typename R::Msg& m, const typename R::Info& info) {
      Received r{topic_, guid_of(info), dds::sequence_of(info), &m.cdr, std::nullopt};
      if constexpr (std::is_same_v<typename PubSubT::type, msg::SimClock_>) {
        const SimTime t = dds::from_msg(m.stamp());
        r.clock_ns = t.ns < 0 ? 0 : static_cast<std::uint64_t>(t.ns);
      }
      cb(r);
    };
    o.on_instance_gone = [this, cb = on_change](const typename R::Info& info) {
      cb(Received{topic_, guid_of(info), dds::sequence_of(info), nullptr, std::nullopt});
    };
    reader_ = std::make_unique<R>(p, topic, o);
  }
  int matched() const override { return reader_->matched(); }

 private:
  std::string topic_;
  std::unique_ptr<dds::Reader<dds::RawCdr<PubSubT>>> reader_;
};

template <class PubSubT>
class SinkOf final : public Sink {
 public:
  SinkOf(dds::Participant& p, const std::string& topic) {
    typename dds::Writer<dds::CdrPassthrough<PubSubT>>::Options o;
    const auto& info = dds::Participant::info(topic);
    const QosRole table = p.roles().get(info.role);
    if (table.durability == Durability::kVolatile) o.role = deep(p, topic);
    writer_ = std::make_unique<dds::Writer<dds::CdrPassthrough<PubSubT>>>(p, topic, o);
  }
  bool write(const std::string& cdr) override {
    if (!codec_.decode(cdr, sample_)) return false;
    return writer_->write(sample_);
  }
  int matched() const override { return writer_->matched(); }
  bool flush(double seconds) override {
    return writer_->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds)) ==
           ReturnCode_t::RETCODE_OK;
  }

 private:
  dds::CdrPassthrough<PubSubT> codec_;
  typename dds::CdrPassthrough<PubSubT>::type sample_;
  std::unique_ptr<dds::Writer<dds::CdrPassthrough<PubSubT>>> writer_;
};

struct TypeOps {
  std::function<std::unique_ptr<Tap>(dds::Participant&, const std::string&, OnReceived)> tap;
  std::function<std::unique_ptr<Sink>(dds::Participant&, const std::string&)> sink;
};

template <class PubSubT>
std::pair<std::string, TypeOps> ops() {
  const PubSubT probe;
  return {probe.getName(),
          TypeOps{[](dds::Participant& p, const std::string& t, OnReceived cb) -> std::unique_ptr<Tap> {
                    return std::make_unique<TapOf<PubSubT>>(p, t, std::move(cb));
                  },
                  [](dds::Participant& p, const std::string& t) -> std::unique_ptr<Sink> {
                    return std::make_unique<SinkOf<PubSubT>>(p, t);
                  }}};
}

/// Every wire type of the topic table, by its DDS type name.
const std::map<std::string, TypeOps>& types() {
  static const std::map<std::string, TypeOps> kTypes{
      ops<msg::SimClock_PubSubType>(),
      ops<msg::WorldInfo_PubSubType>(),
      ops<msg::SensorFrame_PubSubType>(),
      ops<msg::VelocityCommand_PubSubType>(),
      ops<msg::SimRobotState_PubSubType>(),
      ops<msg::SimRobotStates_PubSubType>(),
      ops<msg::LockstepReady_PubSubType>(),
      ops<msg::WorldDescription_PubSubType>(),
      ops<msg::GroundTruthRobot_PubSubType>(),
      ops<msg::RobotStatus_PubSubType>(),
      ops<msg::MapUpdate_PubSubType>(),
      ops<msg::VictimCandidates_PubSubType>(),
      ops<msg::VictimCandidatesBatch_PubSubType>(),
      ops<msg::BehaviourSet_PubSubType>(),
      ops<msg::Alert_PubSubType>(),
      ops<msg::AlertProgress_PubSubType>(),
      ops<msg::AttentionState_PubSubType>(),
      ops<msg::FleetState_PubSubType>(),
      ops<msg::VictimRecord_PubSubType>(),
      ops<msg::RegistryProgress_PubSubType>(),
      ops<msg::InteractionCounts_PubSubType>(),
      ops<msg::ServiceState_PubSubType>(),
      ops<msg::SelectRobot_PubSubType>(),
      ops<msg::JoystickCommand_PubSubType>(),
      ops<msg::WaypointCommand_PubSubType>(),
      ops<msg::BehaviourCommand_PubSubType>(),
      ops<msg::ModeCommand_PubSubType>(),
      ops<msg::EmergencyStop_PubSubType>(),
      ops<msg::VictimLabelCommand_PubSubType>(),
      ops<msg::AlertCommand_PubSubType>(),
      ops<msg::CommandReply_PubSubType>(),
      ops<msg::TrialMetrics_PubSubType>(),
      ops<rosgraph_msgs::msg::dds_::Clock_PubSubType>(),
      ops<tf2_msgs::msg::dds_::TFMessage_PubSubType>(),
      ops<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(),
      ops<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(),
      ops<sensor_msgs::msg::dds_::LaserScan_PubSubType>(),
      ops<nav_msgs::msg::dds_::Odometry_PubSubType>(),
      ops<geometry_msgs::msg::dds_::Twist_PubSubType>(),
  };
  return kTypes;
}

const TypeOps& ops_for(const std::string& topic) {
  const dds::TopicInfo* t = dds::find_topic(topic);
  if (t == nullptr) throw std::invalid_argument("'" + topic + "' is not a topic of the system (docs/topics.md)");
  const auto it = types().find(std::string(t->type));
  if (it == types().end()) throw std::logic_error("no type support for " + std::string(t->type));
  return it->second;
}

}  // namespace

std::unique_ptr<Tap> make_tap(dds::Participant& p, const std::string& topic, OnReceived on_change) {
  return ops_for(topic).tap(p, topic, std::move(on_change));
}

std::unique_ptr<Sink> make_sink(dds::Participant& p, const std::string& topic) { return ops_for(topic).sink(p, topic); }

std::vector<std::string> all_topics(const Profile& profile) {
  std::vector<std::string> out;
  for (const auto& t : dds::kTopics) {
    if (std::string_view(t.name).find("{robot}") == std::string_view::npos) {
      out.emplace_back(t.name);
      continue;
    }
    for (const auto& id : profile.robot_ids()) out.push_back(dds::per_robot(t.name, id));
  }
  return out;
}

}  // namespace usar::recorder
