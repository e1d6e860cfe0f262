#include "common/dds/qos.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace usar::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

Duration_t seconds(double s) { return Duration_t(s); }

template <class Qos>
void apply_common(Qos& q, const QosRole& role, const TimeScale& scale) {
  q.reliability().kind =
      role.reliability == Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = role.durability == Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                        : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = role.history_depth;
  // Fast DDS 2.9 defaults to 10 instances per endpoint: set every limit explicitly.
  // 0 means "unlimited" to its histories (LENGTH_UNLIMITED, -1, makes every write fail in 2.9.1).
  q.resource_limits().max_instances = role.max_instances > 0 ? role.max_instances : 0;
  q.resource_limits().max_samples_per_instance = role.history_depth;
  q.resource_limits().max_samples = 0;
  const double deadline = wall_deadline(role.deadline_s, scale);
  if (deadline > 0.0) q.deadline().period = seconds(deadline);
  if (role.liveliness == Liveliness::kManualByTopic) {
    q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  } else {
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  }
  if (role.lease_s > 0.0) {
    q.liveliness().lease_duration = seconds(role.lease_s);
    q.liveliness().announcement_period = seconds(role.lease_s / 3.0);
  }
  // Payload pools: preallocated from the type's maximum size and grown when a
  // sample is larger (the default); a role whose samples grow in a run (QosRole::
  // payloads_on_demand) allocates each payload at its size and frees it with its sample.
  // Types whose maximum is huge switch to on-demand pools in endpoint.h (with_memory_policy()).
  q.endpoint().history_memory_policy = role.payloads_on_demand
                                           ? eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE
                                           : eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

Locator_t udp_locator(const std::string& host_port, int default_port) {
  std::string host = host_port;
  int port = default_port;
  const auto colon = host_port.rfind(':');
  if (colon != std::string::npos) {
    host = host_port.substr(0, colon);
    try {
      port = std::stoi(host_port.substr(colon + 1));
    } catch (const std::exception&) {
      throw std::runtime_error("bad port in DDS locator '" + host_port + "' (expected host:port)");
    }
  }
  Locator_t loc;
  if (!IPLocator::setIPv4(loc, host))
    throw std::runtime_error("bad IPv4 address in DDS locator '" + host_port + "' (expected e.g. 127.0.0.1:11811)");
  loc.port = static_cast<uint32_t>(port);
  return loc;
}

// Discovery Server i has GUID prefix 44.53.<i>.5f.45.50.52.4f.53.49.4d.41 (what
// `fastdds discovery -i <i>` uses).
std::string server_guid_prefix(std::size_t i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "44.53.%02zx.5f.45.50.52.4f.53.49.4d.41", i);
  return buf;
}

}  // namespace

double wall_deadline(double sim_deadline_s, const TimeScale& scale) {
  if (sim_deadline_s <= 0.0 || scale.lockstep) return 0.0;
  return sim_deadline_s / (scale.speed > 0.0 ? scale.speed : 1.0);
}

fdds::DataWriterQos writer_qos(const QosRole& role, const TimeScale& scale, const HeartbeatConfig& heartbeat) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(q, role, scale);
  // Never block the caller for long: a full reliable history is a KEEP_LAST
  // overwrite, and this bounds any remaining wait.
  q.reliability().max_blocking_time = seconds(0.005);
  // Writer-side only: readers (of any vendor) see plain RTPS heartbeats either way.
  q.reliable_writer_qos().disable_heartbeat_piggyback = !role.heartbeat_piggyback;
  q.reliable_writer_qos().times.heartbeatPeriod = seconds(heartbeat.period_s);
  // No data-sharing delivery. Fast DDS uses it on its own (AUTO) for bounded types between
  // processes on one host: the writer's history in a shared-memory file, guarded by interprocess
  // mutexes. A process killed while it holds one makes its peers throw "Interprocess mutex
  // timeout when locking" out of Fast DDS's threads and abort: the bridge died that way in the
  // lockstep fault-injection test when a controller was killed (CI, stop 21). Every sample goes
  // through the profile's transports instead (dds.transport: UDP by default, for the same reason).
  q.data_sharing().off();
  return q;
}

QosRole reader_role(QosRole role, bool watches_deadline) {
  if (!watches_deadline) role.deadline_s = 0.0;
  return role;
}

fdds::DataReaderQos reader_qos(const QosRole& role, const TimeScale& scale) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(q, role, scale);
  q.data_sharing().off();  // as the writers (writer_qos)
  return q;
}

std::string incompatibility(const fdds::DataWriterQos& w, const fdds::DataReaderQos& r) {
  std::string why;
  auto lack = [&](const std::string& what) { why += (why.empty() ? "" : "; ") + what; };
  if (w.reliability().kind == fdds::BEST_EFFORT_RELIABILITY_QOS && r.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS)
    lack("reliability: a best-effort writer cannot serve a reliable reader");
  if (w.durability().kind < r.durability().kind)
    lack("durability: the writer's (" + std::to_string(static_cast<int>(w.durability().kind)) +
         ") is below the reader's (" + std::to_string(static_cast<int>(r.durability().kind)) +
         "; 0 volatile, 1 transient local)");
  if (r.deadline().period < w.deadline().period)
    lack("deadline: the writer offers a period of " + std::to_string(w.deadline().period.to_ns() * 1e-9) +
         " s, the reader requests " + std::to_string(r.deadline().period.to_ns() * 1e-9) + " s");
  if (w.liveliness().kind < r.liveliness().kind)
    lack("liveliness: the writer's kind (" + std::to_string(static_cast<int>(w.liveliness().kind)) +
         ") is below the reader's (" + std::to_string(static_cast<int>(r.liveliness().kind)) +
         "; 0 automatic, 2 manual by topic)");
  if (r.liveliness().lease_duration < w.liveliness().lease_duration)
    lack("liveliness: the writer's lease is longer than the reader's");
  if (w.ownership().kind != r.ownership().kind) lack("ownership: the writer's and the reader's kinds differ");
  return why;
}

fdds::DomainParticipantQos participant_qos(const DdsConfig& cfg, const std::string& name) {
  fdds::DomainParticipantQos q = fdds::PARTICIPANT_QOS_DEFAULT;
  q.name(name);
  q.transport().use_builtin_transports = false;
  if (cfg.transport == Transport::kUdp || cfg.transport == Transport::kUdpShm) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    for (const auto& iface : cfg.interfaces) udp->interfaceWhiteList.push_back(iface);
    if (cfg.socket_buffer_bytes > 0) {
      udp->receiveBufferSize = static_cast<std::uint32_t>(cfg.socket_buffer_bytes);
      udp->sendBufferSize = static_cast<std::uint32_t>(cfg.socket_buffer_bytes);
    }
    q.transport().user_transports.push_back(udp);
  }
  if (cfg.transport == Transport::kShm || cfg.transport == Transport::kUdpShm) {
    q.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  auto& disc = q.wire_protocol().builtin.discovery_config;
  disc.leaseDuration = seconds(cfg.discovery.lease_s);
  disc.leaseDuration_announcementperiod = seconds(cfg.discovery.announce_s);
  if (cfg.discovery.mode == DiscoveryMode::kServer) {
    disc.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    for (std::size_t i = 0; i < cfg.discovery.servers.size(); ++i) {
      eprosima::fastrtps::rtps::RemoteServerAttributes server;
      server.ReadguidPrefix(server_guid_prefix(i).c_str());
      server.metatrafficUnicastLocatorList.push_back(udp_locator(cfg.discovery.servers[i], 11811));
      disc.m_DiscoveryServers.push_back(server);
    }
  } else {
    for (const auto& peer : cfg.discovery.initial_peers) {
      // Port 0: Fast DDS tries the metatraffic ports of the first participants of the domain.
      q.wire_protocol().builtin.initialPeersList.push_back(udp_locator(peer, 0));
    }
  }
  return q;
}

}  // namespace usar::dds
