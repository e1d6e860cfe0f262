#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <cstdint>
#include <string>

#include "common/core/dds_config.h"

namespace usar::dds {

// The one place where the project's QoS roles become Fast DDS QoS. Both sides
// are set explicitly (Fast DDS 2.9 defaults differ between writers and readers:
// RELIABLE + TRANSIENT_LOCAL vs BEST_EFFORT + VOLATILE).

/// Writer QoS for a role. Deadlines are sim-time seconds scaled by `scale`;
/// reliable writers send heartbeats as `heartbeat` says.
eprosima::fastdds::dds::DataWriterQos writer_qos(const QosRole& role, const TimeScale& scale,
                                                 const HeartbeatConfig& heartbeat = {});

/// Reader QoS for a role; compatible with writer_qos() of the same role.
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosRole& role, const TimeScale& scale);

/// The role a reader requests: `role`, and its deadline only if the reader acts on a missed one
/// (`watches_deadline`: the controllers' sensor reader, the sim's command reader). A keyed
/// reader with a deadline scans all its instances for the next one at every sample and every
/// missed deadline (Fast DDS 2.9.1, DataReaderHistory::get_next_deadline): O(robots) per
/// sample, O(robots^2) per tick for a reader of the whole fleet. Without one it still matches
/// every writer (an infinite requested period accepts any offered).
QosRole reader_role(QosRole role, bool watches_deadline);

/// Why a reader with QoS `r` would not match a writer with QoS `w` by the DDS request-offered
/// rules: reliability and durability (the writer's at least the reader's), deadline (the
/// writer's period at most the reader's), liveliness (kind at least, lease at most the
/// reader's) and ownership (the same). "" = they match.
std::string incompatibility(const eprosima::fastdds::dds::DataWriterQos& w, const eprosima::fastdds::dds::DataReaderQos& r);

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
/// was seen to miss one instance of ten. A role that frees each payload with its sample
/// (QosRole::payloads_on_demand) keeps that policy.
template <class Qos>
void with_memory_policy(Qos& q, std::uint32_t max_size) {
  if (max_size > (1u << 20) &&
      q.endpoint().history_memory_policy == eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE)
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

/// The effective deadline in wall seconds (0 = none) for a sim-time deadline.
double wall_deadline(double sim_deadline_s, const TimeScale& scale);

}  // namespace usar::dds
