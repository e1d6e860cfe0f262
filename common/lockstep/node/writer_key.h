#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include "common/lockstep/peer_wait.h"

namespace usar::lockstep::node {

/// A DDS writer's handle (a sample's publication_handle, a match's last_publication_handle) as
/// the lockstep core's WriterKey: its 16 octets.
inline WriterKey writer_key(const eprosima::fastrtps::rtps::InstanceHandle_t& h) {
  WriterKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = h.value[i];
  return k;
}

}  // namespace usar::lockstep::node
