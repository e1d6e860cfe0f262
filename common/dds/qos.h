#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "common/core/dds_config.h"

namespace usar::dds {

// The one place where the project's QoS roles become Fast DDS QoS. Both sides
// are set explicitly (Fast DDS 2.9 defaults differ between writers and readers:
// RELIABLE + TRANSIENT_LOCAL vs BEST_EFFORT + VOLATILE).

/// Writer QoS for a role. Deadlines are sim-time seconds scaled by `scale`.
eprosima::fastdds::dds::DataWriterQos writer_qos(const QosRole& role, const TimeScale& scale);

/// Reader QoS for a role; compatible with writer_qos() of the same role.
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosRole& role, const TimeScale& scale);

/// Participant QoS: transports, interface whitelist, discovery (multicast or
/// Discovery Server client), participant lease and announcement period.
/// Throws std::runtime_error on a malformed locator.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const DdsConfig& cfg, const std::string& name);

/// The effective deadline in wall seconds (0 = none) for a sim-time deadline.
double wall_deadline(double sim_deadline_s, const TimeScale& scale);

}  // namespace usar::dds
