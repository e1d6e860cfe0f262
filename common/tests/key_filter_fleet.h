#pragma once

// The key filter at fleet scale (issue 20), as one check shared by the plain test
// (common/tests/key_filter_fleet_test.cpp) and the secure one
// (tests/security/secure_key_filter_test.cpp): a reader of N keys in one participant, the writer
// in another; the writer's participant must learn the whole filter from discovery (else it sends
// every key's samples), and the reader must receive its keys' samples only, while an unfiltered
// reader beside it (the control) receives every sample the writer wrote.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "common/dds/endpoint.h"
#include "common/dds/key_filter.h"

namespace usar::dds::fleet_test {

namespace fdds = eprosima::fastdds::dds;

inline bool eventually(const std::function<bool()>& f, int ms = 20000) {
  for (int i = 0; i < ms / 10; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return f();
}

/// robot_0 .. robot_{n-1}.
inline std::vector<std::string> robots(std::size_t n) {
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
inline std::set<std::string> writer_side_keys(const DiscoveredFilters::Seen& s, const char* type_name) {
  if (s.filter_class != kKeyFilterClass) return {};
  using Seq = fdds::LoanableSequence<const char*>;
  const auto n = static_cast<Seq::size_type>(s.parameters.size());
  Seq params(n);
  params.length(n);
  for (Seq::size_type i = 0; i < n; ++i) params[i] = s.parameters[i].c_str();
  fdds::IContentFilter* f = nullptr;
  EXPECT_EQ(key_filter_factory().create_content_filter(kKeyFilterClass, type_name, nullptr, s.expression.c_str(), params, f),
            ReturnCode_t::RETCODE_OK);
  if (f == nullptr) return {};
  const auto keys = static_cast<KeyFilter*>(f)->keys();
  key_filter_factory().delete_content_filter(kKeyFilterClass, f);
  return {keys.begin(), keys.end()};
}

/// One reader of `n` keys (robot_0 .. robot_{n-1}) on `topic` in `sub`, the writer in `pub`
/// (whose listener must be `seen`): the writer's participant learns the filter with every key;
/// the reader receives the first and the last of its robots and neither of the two that are not
/// its own, which the unfiltered control reader does receive. Each wait (matching, discovery,
/// delivery) gives up after `deadline_ms`.
template <class PubSubT>
void expect_writer_filters_for(Participant& pub, DiscoveredFilters& seen, Participant& sub, std::string_view topic,
                               std::size_t n, int deadline_ms = 20000) {
  using Msg = typename PubSubT::type;
  const std::vector<std::string> keys = robots(n);
  struct Got {
    std::mutex m;
    std::multiset<std::string> ids;
    bool sentinel = false;
  } filtered, all;
  auto collect = [](Got& g) {
    return [&g](const Msg& s, const auto&) {
      std::lock_guard<std::mutex> l(g.m);
      if (s.tick() == 999)
        g.sentinel = true;
      else
        g.ids.insert(s.robot_id());
    };
  };
  typename Reader<PubSubT>::Options o;
  o.keys = keys;
  o.on_sample = collect(filtered);
  Reader<PubSubT> reader(sub, topic, o);
  typename Reader<PubSubT>::Options co;
  co.on_sample = collect(all);
  Reader<PubSubT> control(sub, topic, co);
  Writer<PubSubT> writer(pub, topic);
  // Every end matched: a reliable sample written before the reader knows its writer can be lost.
  ASSERT_TRUE(eventually([&] { return writer.matched() == 2 && reader.matched() == 1 && control.matched() == 1; }, deadline_ms))
      << "writer matched " << writer.matched() << ", reader " << reader.matched() << ", control " << control.matched();
  const std::string name(topic);
  ASSERT_TRUE(eventually([&] { return seen.on(name).size() == 2; }, deadline_ms)) << seen.on(name).size() << " readers discovered";
  std::vector<DiscoveredFilters::Seen> with_filter;
  for (const auto& s : seen.on(name))
    if (!s.filter_class.empty()) with_filter.push_back(s);
  ASSERT_EQ(with_filter.size(), 1u)
      << n << " keys: the writer's participant discovered " << with_filter.size()
      << " of the 2 readers with a filter (want the filtered one only), so it sends every robot's samples";
  EXPECT_EQ(with_filter[0].filter_class, kKeyFilterClass);
  EXPECT_EQ(writer_side_keys(with_filter[0], PubSubT().getName()), std::set<std::string>(keys.begin(), keys.end()))
      << n << " keys: the filter the writer builds does not pass exactly the reader's robots";
  // Deliveries: the first and the last of its robots, two that are not its own, then a sentinel.
  const std::vector<std::string> written{keys.front(), keys.back(), "robot_" + std::to_string(n), "robot_x"};
  for (const std::string& id : written) {
    Msg s;
    s.robot_id(id);
    ASSERT_TRUE(writer.write(s));
  }
  Msg last;
  last.robot_id(keys.front());
  last.tick(999);
  ASSERT_TRUE(writer.write(last));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> a(filtered.m), b(all.m);
    return filtered.sentinel && all.sentinel;
  }, deadline_ms)) << n << " keys: the sentinel did not reach both readers";
  std::lock_guard<std::mutex> a(filtered.m), b(all.m);
  EXPECT_EQ(all.ids, std::multiset<std::string>(written.begin(), written.end()))
      << "the control (unfiltered) reader did not get every sample written";
  EXPECT_EQ(filtered.ids, (std::multiset<std::string>{keys.front(), keys.back()}));
}

}  // namespace usar::dds::fleet_test
