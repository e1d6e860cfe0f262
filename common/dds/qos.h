#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <algorithm>
#include <cstdint>
#include <string>

#include "common/core/dds_config.h"

namespace usar::dds {

// The one place where the project's QoS roles become Fast DDS QoS. Both sides
// are set explicitly (Fast DDS 2.9 defaults differ between writers and readers:
// RELIABLE + TRANSIENT_LOCAL vs BEST_EFFORT + VOLATILE).

/// What an endpoint may ask for on top of its role (Writer/Reader::Options): more history, and
/// durability. A durable writer still matches every reader of its topic; a durable reader
/// matches only durable writers.
struct RoleAdjust {
  int min_history = 0;           ///< keep at least this many samples per instance
  bool transient_local = false;  ///< durable (late joiners get the history) even if the role is not

  QosRole apply(QosRole r) const {
    r.history_depth = std::max(r.history_depth, min_history);
    if (transient_local) r.durability = Durability::kTransientLocal;
    return r;
  }
};

/// Writer QoS for a role. Deadlines are sim-time seconds scaled by `scale`;
/// reliable writers send heartbeats as `heartbeat` says.
eprosima::fastdds::dds::DataWriterQos writer_qos(const QosRole& role, const TimeScale& scale,
                                                 const HeartbeatConfig& heartbeat = {});

/// Reader QoS for a role; compatible with writer_qos() of the same role.
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosRole& role, const TimeScale& scale);

/// Participant QoS: transports, interface whitelist, discovery (multicast or
/// Discovery Server client), participant lease and announcement period.
/// Throws std::runtime_error on a malformed locator.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const DdsConfig& cfg, const std::string& name);

/// Payload memory for a type of maximum serialized size `max_size` bytes: a
/// pool preallocated at that size (grown on demand) up to 1 MiB; above it,
/// payloads allocated as samples need them and reused. fastddsgen sizes
/// unbounded sequences at 100 elements per level, so BehaviourSet_'s maximum is
/// ~285 MB: preallocating 100 of those reserved ~28 GB per reader and made
/// fork() fail. The on-demand pool is not the default because with it, in Fast
/// DDS 2.9.1, a late-joining reader of a transient-local keyed topic (alerts)
/// was seen to miss one instance of ten.
template <class Qos>
void with_memory_policy(Qos& q, std::uint32_t max_size) {
  if (max_size > (1u << 20))
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

/// The effective deadline in wall seconds (0 = none) for a sim-time deadline.
double wall_deadline(double sim_deadline_s, const TimeScale& scale);

}  // namespace usar::dds
