#pragma once
// A sample's CDR bytes through the generated type support, both ways: what Fast DDS puts on
// the wire (encapsulation header included) and what the bridge forwards to Foxglove clients.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace usar::dds {

/// CDR bytes of a sample, exactly as Fast DDS puts them on the wire (encapsulation header
/// included); empty if the type support refuses it.
template <class PubSubT>
std::string to_cdr(const typename PubSubT::type& m) {
  PubSubT t;
  void* p = const_cast<void*>(static_cast<const void*>(&m));
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.getSerializedSizeProvider(p)());
  if (!t.serialize(p, &payload)) return {};
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

/// Decodes CDR bytes (with their encapsulation header) into `out`; false if they do not decode.
template <class PubSubT>
bool from_cdr(std::string_view bytes, typename PubSubT::type& out) {
  PubSubT t;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return t.deserialize(&payload, &out);
}

}  // namespace usar::dds
