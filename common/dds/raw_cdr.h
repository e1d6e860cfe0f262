#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace usar::dds {

/// A sample of `Msg` together with the CDR bytes it was decoded from, exactly
/// as they arrived (encapsulation header included). It *is* a `Msg`, so code
/// written for the decoded sample takes it unchanged.
template <class Msg>
struct WithCdr : Msg {
  std::string cdr;
};

/// Type support for readers that must pass samples on as received (the HMI
/// bridge forwards DDS topics to Foxglove clients as `encoding: cdr`): it
/// registers under the generated type's name, decodes with the generated code,
/// and keeps the received payload in WithCdr::cdr. Nothing is re-encoded, so a
/// sample from another vendor's writer goes out byte for byte as it came.
///
/// On the wire it is the generated type. Its samples are WithCdr<Msg>, whose
/// `Msg` part sits at the same address, so a plain `Msg` writer may share it
/// (serialize, size and key only read the `Msg` part); a plain `Msg` *reader*
/// may not, and Participant::topic() refuses that mix.
template <class PubSubT>
class RawCdr final : public eprosima::fastdds::dds::TopicDataType {
 public:
  using Plain = PubSubT;
  using Msg = typename PubSubT::type;
  using type = WithCdr<Msg>;

  RawCdr() {
    // The generated types are not polymorphic, so the Msg base of WithCdr sits at offset 0
    // (as_msg relies on it); checked once per registration rather than assumed.
    type probe;
    if (static_cast<void*>(static_cast<Msg*>(&probe)) != static_cast<void*>(&probe))
      throw std::logic_error(std::string("WithCdr<") + inner_.getName() + ">: the message is not at offset 0");
    setName(inner_.getName());
    m_typeSize = inner_.m_typeSize;
    m_isGetKeyDefined = inner_.m_isGetKeyDefined;
    auto_fill_type_information(inner_.auto_fill_type_information());
    auto_fill_type_object(inner_.auto_fill_type_object());
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return inner_.serialize(as_msg(data), payload);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<type*>(data);
    s->cdr.assign(reinterpret_cast<const char*>(payload->data), payload->length);
    return inner_.deserialize(payload, static_cast<Msg*>(s));
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return inner_.getSerializedSizeProvider(as_msg(data));
  }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    return inner_.getKey(as_msg(data), handle, force_md5);
  }
  void* createData() override { return new type(); }
  void deleteData(void* data) override { delete static_cast<type*>(data); }

 private:
  // `data` is a WithCdr<Msg> (this type's own samples) or a plain Msg (a plain writer
  // sharing the registration); either way its Msg part starts at `data`.
  static void* as_msg(void* data) { return data; }

  PubSubT inner_;
};

/// Type support for writers that put recorded samples back on the wire unchanged (replay):
/// serialize() copies WithCdr::cdr (encapsulation header included) byte for byte; the decoded
/// `Msg` part must hold the same sample, because the key (instance) is computed from it.
/// Registers under the generated type's name, so readers of any vendor see the generated type.
template <class PubSubT>
class CdrPassthrough final : public eprosima::fastdds::dds::TopicDataType {
 public:
  using Msg = typename PubSubT::type;
  using type = WithCdr<Msg>;

  CdrPassthrough() {
    setName(inner_.getName());
    m_typeSize = inner_.m_typeSize;
    m_isGetKeyDefined = inner_.m_isGetKeyDefined;
    auto_fill_type_information(inner_.auto_fill_type_information());
    auto_fill_type_object(inner_.auto_fill_type_object());
  }

  /// Decodes `cdr` into `out` (the Msg part and the bytes); false if the bytes are not a `Msg`.
  bool decode(const std::string& cdr, type& out) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
    std::copy(cdr.begin(), cdr.end(), reinterpret_cast<char*>(payload.data));
    payload.length = static_cast<std::uint32_t>(cdr.size());
    out.cdr = cdr;
    try {
      return inner_.deserialize(&payload, static_cast<Msg*>(&out));
    } catch (const std::exception&) {
      return false;  // fastcdr throws on truncated input
    }
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* s = static_cast<const type*>(data);
    if (s->cdr.size() < 4 || s->cdr.size() > payload->max_size) return false;
    std::copy(s->cdr.begin(), s->cdr.end(), reinterpret_cast<char*>(payload->data));
    payload->length = static_cast<std::uint32_t>(s->cdr.size());
    payload->encapsulation = s->cdr[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<type*>(data);
    s->cdr.assign(reinterpret_cast<const char*>(payload->data), payload->length);
    return inner_.deserialize(payload, static_cast<Msg*>(s));
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* s = static_cast<const type*>(data);
    return [n = static_cast<std::uint32_t>(s->cdr.size())] { return n; };
  }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    return inner_.getKey(static_cast<Msg*>(static_cast<type*>(data)), handle, force_md5);
  }
  void* createData() override { return new type(); }
  void deleteData(void* data) override { delete static_cast<type*>(data); }

 private:
  PubSubT inner_;
};

template <class T>
struct is_raw_cdr : std::false_type {};
template <class P>
struct is_raw_cdr<RawCdr<P>> : std::true_type {};

}  // namespace usar::dds
