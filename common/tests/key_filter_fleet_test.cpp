// The key filter at fleet scale (issue 20): a controller process reads its 250 (or 1,000)
// robots' frames through one key-filtered reader, and a writer in another participant must
// filter for it, which it can only do if discovery carried the whole filter to it.
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "common/dds/endpoint.h"
#include "common/dds/key_filter.h"
#include "common/dds/topics.h"

namespace usar::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msg = usar_msgs::msg::dds_;

DdsConfig test_dds() {
  DdsConfig d;
  const char* env = std::getenv("USAR_DOMAIN");
  d.domain = env ? std::atoi(env) : 151;
  return d;
}

bool eventually(const std::function<bool()>& f, int ms = 20000) {
  for (int i = 0; i < ms / 10; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return f();
}

std::vector<std::string> robots(std::size_t n) {
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < n; ++i) ids.push_back("robot_" + std::to_string(i));
  return ids;
}

/// What a participant learnt from discovery about each remote reader's content filter:
/// exactly what its writers filter with (Fast DDS's ReaderProxyData::content_filter()).
class DiscoveredFilters final : public fdds::DomainParticipantListener {
 public:
  struct Seen {
    std::string topic, filter_class, expression;
    std::vector<std::string> parameters;
  };
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    if (info.status != S::DISCOVERED_READER && info.status != S::CHANGED_QOS_READER) return;
    const auto& cf = info.info.content_filter();
    Seen s{info.info.topicName().to_string(), cf.filter_class_name.to_string(), cf.filter_expression, {}};
    for (const auto& p : cf.expression_parameters) s.parameters.push_back(p.to_string());
    std::lock_guard<std::mutex> l(m_);
    readers_[info.info.guid()] = std::move(s);
  }
  std::vector<Seen> on(const std::string& topic) {
    std::lock_guard<std::mutex> l(m_);
    std::vector<Seen> out;
    for (const auto& [g, s] : readers_)
      if (s.topic == topic) out.push_back(s);
    return out;
  }

 private:
  std::mutex m_;
  std::map<eprosima::fastrtps::rtps::GUID_t, Seen> readers_;
};

/// The keys a writer-side USAR_KEY filter built from `s` passes (through the factory, as Fast
/// DDS builds it for a remote reader); empty if `s` carries no USAR_KEY filter.
std::set<std::string> writer_side_keys(const DiscoveredFilters::Seen& s) {
  if (s.filter_class != kKeyFilterClass) return {};
  fdds::LoanableSequence<const char*>::size_type n =
      static_cast<fdds::LoanableSequence<const char*>::size_type>(s.parameters.size());
  fdds::LoanableSequence<const char*> params(n);
  params.length(n);
  for (decltype(n) i = 0; i < n; ++i) params[i] = s.parameters[i].c_str();
  fdds::IContentFilter* f = nullptr;
  EXPECT_EQ(key_filter_factory().create_content_filter(kKeyFilterClass, std::string(type::kVelocityCommand).c_str(), nullptr,
                                                       s.expression.c_str(), params, f),
            ReturnCode_t::RETCODE_OK);
  if (f == nullptr) return {};
  const auto keys = static_cast<KeyFilter*>(f)->keys();
  key_filter_factory().delete_content_filter(kKeyFilterClass, f);
  return {keys.begin(), keys.end()};
}

// One controller process's reader of `n` robots (robot_0 .. robot_{n-1}) and the sim's writer
// in another participant: the writer's participant learns the filter with every key, and the
// reader receives its robots and no other.
void expect_writer_filters_for(std::size_t n) {
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "key_filter_fleet_pub");
  DiscoveredFilters seen;
  ASSERT_EQ(pub.native()->set_listener(&seen, fdds::StatusMask::none()), ReturnCode_t::RETCODE_OK);
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "key_filter_fleet_sub");
  const std::vector<std::string> keys = robots(n);
  std::mutex m;
  std::multiset<std::string> got;
  bool sentinel = false;
  Reader<msg::VelocityCommand_PubSubType>::Options o;
  o.keys = keys;
  o.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    if (c.tick() == 999)
      sentinel = true;
    else
      got.insert(c.robot_id());
  };
  Reader<msg::VelocityCommand_PubSubType> reader(sub, topic::kCmdVel, o);
  Writer<msg::VelocityCommand_PubSubType> writer(pub, topic::kCmdVel);
  // Both ends matched: a reliable sample written before the reader knows its writer can be lost.
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1 && reader.matched() == 1; }))
      << "writer matched " << writer.matched() << ", reader " << reader.matched();
  ASSERT_TRUE(eventually([&] { return !seen.on(std::string(topic::kCmdVel)).empty(); }));
  const auto readers = seen.on(std::string(topic::kCmdVel));
  ASSERT_EQ(readers.size(), 1u);
  EXPECT_EQ(readers[0].filter_class, kKeyFilterClass)
      << n << " keys: the writer's participant discovered the reader without its filter (" << readers[0].parameters.size()
      << " parameters, expression of " << readers[0].expression.size() << " chars), so it sends every robot's samples";
  EXPECT_EQ(writer_side_keys(readers[0]), std::set<std::string>(keys.begin(), keys.end()))
      << n << " keys: the filter the writer builds does not pass exactly the reader's robots";
  // Deliveries: the first and the last of its robots, two that are not its own, then a sentinel.
  for (const std::string& id : {keys.front(), keys.back(), std::string("robot_") + std::to_string(n),
                                std::string("robot_x")}) {
    msg::VelocityCommand_ c;
    c.robot_id(id);
    ASSERT_TRUE(writer.write(c));
  }
  msg::VelocityCommand_ last;
  last.robot_id(keys.front());
  last.tick(999);
  ASSERT_TRUE(writer.write(last));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return sentinel;
  }));
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(got, (std::multiset<std::string>{keys.front(), keys.back()}));
}

TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersForTenRobots) { expect_writer_filters_for(10); }
TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersFor250Robots) { expect_writer_filters_for(250); }
TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersFor1000Robots) { expect_writer_filters_for(1000); }
TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersFor2000Robots) { expect_writer_filters_for(2000); }

TEST(KeyFilterFleet, AFilterTooLargeForDiscoveryIsRefusedRatherThanAnnouncedWithoutIt) {
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "key_filter_fleet_refuse");
  Reader<msg::VelocityCommand_PubSubType>::Options o;
  o.keys = robots(2500);  // 105 parameters: a remote writer would parse none of them
  EXPECT_THROW(Reader<msg::VelocityCommand_PubSubType>(sub, topic::kCmdVel, o), std::runtime_error);
  o.keys = robots(2000);  // the control: 84 parameters fit
  EXPECT_NO_THROW(Reader<msg::VelocityCommand_PubSubType>(sub, topic::kCmdVel, o));
}

}  // namespace
}  // namespace usar::dds
