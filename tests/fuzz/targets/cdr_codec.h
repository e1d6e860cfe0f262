#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

// CDR through the generated type support (fastddsgen's PubSubTypes over fastcdr), as a DDS
// reader and writer use it: for the CDR fuzz target and its seed writer.
namespace usar::fuzz {

/// `bytes` (encapsulation header included) decoded as Msg, or nothing if they do not decode.
template <class PubSub, class Msg>
std::optional<Msg> cdr_decode(std::string_view bytes) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  Msg m;
  try {
    if (!type.deserialize(&p, &m)) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return m;
}

/// `m` in CDR, encapsulation header included.
template <class PubSub, class Msg>
std::string cdr_encode(const Msg& m) {
  PubSub type;
  Msg copy = m;
  eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &p)) return {};
  return std::string(reinterpret_cast<const char*>(p.data), p.length);
}

}  // namespace usar::fuzz
