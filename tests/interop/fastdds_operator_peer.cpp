// An external operator tool written against the IDL only: Fast DDS's own API and the types
// fastddsgen makes from idl/, nothing of this project's DDS layer, with the QoS that
// docs/operator-api.md tells a client to use (what any third-party tool would do).
//
//   fastdds_operator_peer operator-api ROBOT SECONDS
//       a durable replies reader, then a waypoint, a gain change and a malformed joystick command,
//       each written once; prints every reply; exits 0 when the first two were accepted and the
//       third rejected.
//   fastdds_operator_peer late-reader OPERATOR SECONDS durable|volatile ID...
//       a replies reader made now, after the replies to ID... were written; then a probe (a
//       malformed joystick command of OPERATOR, resent under a new id each second until answered).
//       Prints "late reader got ID" for each ID that arrived before the probe's reply and exits 0
//       once the probe is answered (1 at the deadline). Replies come in the writer's order, so an
//       earlier reply that did not come before the probe's never comes.
//
// The domain comes from USAR_DOMAIN.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <usar_idl/operatorPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

// One participant with its publisher, subscriber and topics; deletes them all on exit.
class Tool {
 public:
  explicit Tool(int domain) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
    if (participant_ == nullptr) throw std::runtime_error("create_participant failed");
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) throw std::runtime_error("publisher/subscriber failed");
  }
  ~Tool() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Tool(const Tool&) = delete;
  Tool& operator=(const Tool&) = delete;

  template <class PubSubT>
  fdds::Topic* topic(const std::string& name) {
    fdds::TypeSupport type(new PubSubT());
    type.register_type(participant_);
    fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("create_topic " + name + " failed");
    return t;
  }
  /// The replies reader docs/operator-api.md describes: reliable, keep last 64, transient local
  /// (or volatile, to show what a volatile reader misses).
  fdds::DataReader* replies_reader(bool durable) {
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = durable ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 64;
    q.resource_limits().max_samples_per_instance = 64;
    q.resource_limits().max_instances = 0;
    q.resource_limits().max_samples = 0;
    auto* r = subscriber_->create_datareader(topic<msg::CommandReply_PubSubType>("rt/usar/operator/replies"), q);
    if (r == nullptr) throw std::runtime_error("create_datareader failed");
    return r;
  }
  /// A command writer: reliable, volatile, keep last 64 (the operator role).
  template <class PubSubT>
  fdds::DataWriter* command_writer(const std::string& name) {
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 64;
    auto* w = publisher_->create_datawriter(topic<PubSubT>(name), q);
    if (w == nullptr) throw std::runtime_error("create_datawriter " + name + " failed");
    return w;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

bool wait_matched(fdds::DataWriter* w, Clock::time_point end) {
  while (Clock::now() < end) {
    fdds::PublicationMatchedStatus s;
    if (w->get_publication_matched_status(s) == ReturnCode_t::RETCODE_OK && s.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Takes the next valid reply, printing it; false when none is waiting.
bool take_reply(fdds::DataReader* r, msg::CommandReply_& out) {
  fdds::SampleInfo info;
  while (r->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const bool ok = out.status() == msg::REPLY_ACCEPTED;
    std::printf("reply %s: %s%s%s\n", out.command_id().c_str(), ok ? "accepted" : "rejected", ok ? "" : ": ",
                ok ? "" : out.reason().c_str());
    std::fflush(stdout);
    return true;
  }
  return false;
}

msg::JoystickCommand_ malformed_joystick(const std::string& id, const std::string& op, const std::string& robot) {
  msg::JoystickCommand_ j;
  j.command_id(id);
  j.operator_id(op);
  j.robot_id(robot);
  j.forward(std::numeric_limits<double>::quiet_NaN());
  return j;
}

int operator_api(Tool& tool, const std::string& robot, double seconds) {
  auto* replies = tool.replies_reader(true);
  auto* wp = tool.command_writer<msg::WaypointCommand_PubSubType>("rt/usar/operator/waypoints");
  auto* bh = tool.command_writer<msg::BehaviourCommand_PubSubType>("rt/usar/operator/behaviour");
  auto* js = tool.command_writer<msg::JoystickCommand_PubSubType>("rt/usar/operator/joystick");
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  if (!wait_matched(wp, end) || !wait_matched(bh, end) || !wait_matched(js, end)) {
    std::fprintf(stderr, "the bridge's operator readers did not match\n");
    return 1;
  }
  msg::WaypointCommand_ w;
  w.command_id("fdds-wp-1");
  w.operator_id("fastdds-operator");
  w.robot_id(robot);
  w.action(msg::WAYPOINT_ADD);
  msg::Point2D_ p;
  p.x(10.0);
  p.y(10.0);
  w.points().push_back(p);
  wp->write(&w);
  msg::BehaviourCommand_ b;
  b.command_id("fdds-gain-1");
  b.operator_id("fastdds-operator");
  b.robot_id(robot);
  b.action(msg::BEHAVIOUR_SET_PARAM);
  b.behaviour("explore");
  b.schema("avoid_static_obstacles");
  b.param("gain");
  b.value(1.5);
  bh->write(&b);
  auto j = malformed_joystick("fdds-bad-1", "fastdds-operator", robot);
  js->write(&j);

  int got_wp = -1, got_gain = -1, got_bad = -1;
  msg::CommandReply_ r;
  while (Clock::now() < end && (got_wp < 0 || got_gain < 0 || got_bad < 0)) {
    if (!take_reply(replies, r)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const int ok = r.status() == msg::REPLY_ACCEPTED;
    if (r.command_id() == "fdds-wp-1") got_wp = ok;
    if (r.command_id() == "fdds-gain-1") got_gain = ok;
    if (r.command_id() == "fdds-bad-1") got_bad = ok;
  }
  if (got_wp < 0 || got_gain < 0 || got_bad < 0) {
    fdds::SubscriptionMatchedStatus m;
    replies->get_subscription_matched_status(m);
    std::fprintf(stderr, "not every reply came: replies reader matched %d writer(s)\n", m.current_count);
  }
  return (got_wp == 1 && got_gain == 1 && got_bad == 0) ? 0 : 1;
}

int late_reader(Tool& tool, const std::string& op, double seconds, bool durable, const std::set<std::string>& ids) {
  auto* replies = tool.replies_reader(durable);
  auto* js = tool.command_writer<msg::JoystickCommand_PubSubType>("rt/usar/operator/joystick");
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  if (!wait_matched(js, end)) {
    std::fprintf(stderr, "the bridge's joystick reader did not match\n");
    return 1;
  }
  std::set<std::string> probes;
  msg::CommandReply_ r;
  int n = 0;
  while (Clock::now() < end) {
    const std::string probe = "late-probe-" + std::to_string(++n);
    probes.insert(probe);
    auto j = malformed_joystick(probe, op, "robot_1");
    js->write(&j);
    const auto next = Clock::now() + std::chrono::seconds(1);
    while (Clock::now() < next) {
      if (!take_reply(replies, r)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      if (ids.count(r.command_id()) != 0) std::printf("late reader got %s\n", r.command_id().c_str());
      if (probes.count(r.command_id()) != 0) {
        std::printf("probe %s answered\n", r.command_id().c_str());
        std::fflush(stdout);
        return 0;
      }
    }
  }
  std::fprintf(stderr, "no probe answered within %.1f s\n", seconds);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: fastdds_operator_peer operator-api ROBOT SECONDS | late-reader OPERATOR SECONDS "
                 "durable|volatile ID...\n");
    return 2;
  }
  const char* env = std::getenv("USAR_DOMAIN");
  try {
    Tool tool(env != nullptr ? std::atoi(env) : 0);
    const std::string mode = argv[1];
    if (mode == "operator-api") return operator_api(tool, argv[2], std::atof(argv[3]));
    if (mode == "late-reader" && argc >= 5) {
      const std::string durability = argv[4];
      if (durability != "durable" && durability != "volatile") {
        std::fprintf(stderr, "durability must be durable or volatile, not '%s'\n", argv[4]);
        return 2;
      }
      std::set<std::string> ids(argv + 5, argv + argc);
      return late_reader(tool, argv[2], std::atof(argv[3]), durability == "durable", ids);
    }
    std::fprintf(stderr, "unknown mode '%s'\n", argv[1]);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fastdds_operator_peer: %s\n", e.what());
    return 1;
  }
}
