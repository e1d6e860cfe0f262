#pragma once

#include <memory>
#include <string_view>
#include <type_traits>
#include <vector>

#include "common/dds/cdr_only.h"
#include "common/dds/endpoint.h"
#include "hmi_bridge/node/command_path.h"
#include "hmi_bridge/node/console_server.h"
#include "hmi_bridge/node/fleet_monitor.h"
#include "hmi_bridge/node/merged_map_publisher.h"
#include "hmi_bridge/node/sim_clock.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// The bridge's DDS readers: every sample is converted once and handed to the class it updates
/// (SimClock, CommandPath, FleetMonitor, MergedMapPublisher), then passed on to WebSocket
/// clients as received. Holds no lock across those calls (each takes its own). Destroy (or
/// clear()) before the classes it calls.
class BridgeInputs {
 public:
  struct Targets {
    SimClock& clock;
    ConsoleServer& console;
    CommandPath& commands;
    FleetMonitor& fleet;
    MergedMapPublisher& maps;
  };

  /// Creates every reader (the console's passthrough topics only if its server runs).
  BridgeInputs(const Profile& profile, dds::Participant& participant, Targets targets);
  /// Deletes the readers: no callback runs after this returns.
  void clear() { readers_.clear(); }

 private:
  void subscribe_commands();
  void subscribe_world();
  void subscribe_console_only();
  void subscribe_knowledge();
  void subscribe_victims_and_maps();
  void subscribe_ros2();

  template <class PubSubT, class F>
  void reader(std::string_view topic, F on_sample) {
    typename dds::Reader<PubSubT>::Options o;
    o.on_sample = [on_sample](const typename PubSubT::type& m, const auto&) { on_sample(m); };
    readers_.push_back(std::make_shared<dds::Reader<PubSubT>>(participant_, topic, o));
  }
  /// A reader whose samples keep their received CDR bytes (dds::WithCdr), for forwarding;
  /// `on_sample(m)`, or `on_sample(m, info)` to see the SampleInfo too.
  template <class PubSubT, class F>
  void raw_reader(std::string_view topic, F on_sample) {
    using Raw = dds::RawCdr<PubSubT>;
    typename dds::Reader<Raw>::Options o;
    o.on_sample = [on_sample](const typename Raw::type& m, const typename dds::Reader<Raw>::Info& info) {
      if constexpr (std::is_invocable_v<F, const typename Raw::type&, const typename dds::Reader<Raw>::Info&>)
        on_sample(m, info);
      else
        on_sample(m);
    };
    readers_.push_back(std::make_shared<dds::Reader<Raw>>(participant_, topic, o));
  }

  /// A reader whose samples are only their received CDR bytes (dds::CdrOnly: nothing decoded).
  template <class PubSubT, class F>
  void bytes_reader(std::string_view topic, F on_sample) {
    using Bytes = dds::CdrOnly<PubSubT>;
    typename dds::Reader<Bytes>::Options o;
    o.on_sample = [on_sample](const typename Bytes::type& m, const auto&) { on_sample(m); };
    readers_.push_back(std::make_shared<dds::Reader<Bytes>>(participant_, topic, o));
  }
  const Profile& profile_;
  dds::Participant& participant_;
  Targets t_;
  std::vector<std::shared_ptr<void>> readers_;
};

}  // namespace usar::bridge
