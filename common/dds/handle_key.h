#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace usar::dds {

/// A DDS instance handle (a sample's instance_handle or publication_handle, a status's
/// last_*_handle: a key hash, or a writer's GUID) as the plain 16 octets the cores key by
/// (the sim's CommandIntake instances, the lockstep's PeerLiveness writers).
inline std::array<std::uint8_t, 16> handle_key(const eprosima::fastrtps::rtps::InstanceHandle_t& h) {
  std::array<std::uint8_t, 16> k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = h.value[i];
  return k;
}

}  // namespace usar::dds
