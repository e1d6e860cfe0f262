#pragma once
// Type support for readers that pass samples on as received and decode one only when it is
// needed (the HMI bridge's pass-through topics). Beside raw_cdr.h, which decodes on receipt.
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <string>

#include "common/dds/cdr.h"

namespace usar::dds {

/// A sample kept only as the CDR bytes it arrived as (encapsulation header included), not decoded:
/// for readers that pass samples on and decode one only when it is needed (from_cdr<PubSubT>).
template <class Msg>
struct CdrBytes {
  std::string cdr;
};

/// Type support for such readers (the HMI bridge's pass-through topics: sensor frames and sim
/// robot states, which nothing in the bridge reads but WebSocket clients): registers under the
/// generated type's name and decodes nothing on receipt; deserialize() only copies the payload.
/// The key, when Fast DDS needs it (a writer that sent no key hash), is decoded from the bytes.
/// For readers only: it serializes nothing, so no writer of this participant may share it.
template <class PubSubT>
class CdrOnly final : public eprosima::fastdds::dds::TopicDataType {
 public:
  using Msg = typename PubSubT::type;
  using type = CdrBytes<Msg>;

  CdrOnly() {
    setName(inner_.getName());
    m_typeSize = inner_.m_typeSize;
    m_isGetKeyDefined = inner_.m_isGetKeyDefined;
    auto_fill_type_information(inner_.auto_fill_type_information());
    auto_fill_type_object(inner_.auto_fill_type_object());
  }

  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<type*>(data)->cdr.assign(reinterpret_cast<const char*>(payload->data), payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [n = static_cast<std::uint32_t>(static_cast<const type*>(data)->cdr.size())] { return n; };
  }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    Msg m;
    try {
      if (!from_cdr<PubSubT>(static_cast<const type*>(data)->cdr, m)) return false;
    } catch (const std::exception&) {
      return false;  // fastcdr throws on truncated input
    }
    return inner_.getKey(&m, handle, force_md5);
  }
  void* createData() override { return new type(); }
  void deleteData(void* data) override { delete static_cast<type*>(data); }

 private:
  PubSubT inner_;
};

}  // namespace usar::dds
