#include "common/dds/key_filter.h"

#include <cstring>

namespace usar::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

bool KeyFilter::matches(const unsigned char* data, std::size_t size) const {
  // Encapsulation (RTPS 10.5): 2 bytes scheme id (0x0000 CDR_BE, 0x0001 CDR_LE), 2 bytes options.
  if (data == nullptr || size < 8) return false;
  const bool little_endian = (data[1] & 0x01) != 0;
  const std::uint32_t len = little_endian
                                ? (std::uint32_t{data[4]} | std::uint32_t{data[5]} << 8 | std::uint32_t{data[6]} << 16 |
                                   std::uint32_t{data[7]} << 24)
                                : (std::uint32_t{data[7]} | std::uint32_t{data[6]} << 8 | std::uint32_t{data[5]} << 16 |
                                   std::uint32_t{data[4]} << 24);
  if (len == 0 || len > size - 8) return false;
  const char* str = reinterpret_cast<const char*>(data + 8);
  const std::size_t n = len - 1;  // CDR strings count their terminating NUL
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& k : keys_)
    if (k.size() == n && std::memcmp(k.data(), str, n) == 0) return true;
  return false;
}

std::vector<std::string> KeyFilter::keys() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return keys_;
}

void KeyFilter::set_keys(std::vector<std::string> keys) {
  std::lock_guard<std::mutex> lock(mutex_);
  keys_ = std::move(keys);
}

std::vector<std::string> key_filter_parameters(const std::vector<std::string>& keys) {
  std::vector<std::string> params;
  for (const auto& k : keys) params.push_back("'" + k + "'");
  return params;
}

bool KeyFilter::evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const {
  return matches(payload.data, payload.length);
}

ReturnCode KeyFilterFactory::create_content_filter(const char*, const char*, const fdds::TopicDataType*, const char*,
                                                   const ParameterSeq& params, fdds::IContentFilter*& instance) {
  std::vector<std::string> keys;
  for (fdds::LoanableCollection::size_type i = 0; i < params.length(); ++i) {
    std::string v = params[i];
    if (v.size() >= 2 && v.front() == '\'' && v.back() == '\'') v = v.substr(1, v.size() - 2);
    keys.push_back(std::move(v));
  }
  if (instance != nullptr)
    static_cast<KeyFilter*>(instance)->set_keys(std::move(keys));  // new parameters: it may be in use
  else
    instance = new KeyFilter(std::move(keys));
  return ReturnCode::RETCODE_OK;
}

ReturnCode KeyFilterFactory::delete_content_filter(const char*, fdds::IContentFilter* instance) {
  delete static_cast<KeyFilter*>(instance);
  return ReturnCode::RETCODE_OK;
}

KeyFilterFactory& key_filter_factory() {
  static KeyFilterFactory f;
  return f;
}

std::string key_filter_expression(std::string_view field, std::size_t count) {
  std::string e;
  for (std::size_t i = 0; i < count; ++i)
    e += (i ? " OR " : "") + std::string(field) + " = %" + std::to_string(i);
  return e;
}

}  // namespace usar::dds
