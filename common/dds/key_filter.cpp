#include "common/dds/key_filter.h"

#include <cstring>
#include <stdexcept>

#include "common/dds/key_filter_limits.h"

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

// The keys in order, joined by ',' into as few quoted parameters of at most
// kKeyFilterParameterChars characters as they fit in: 250 ids like robot_123 take 10 parameters,
// 1,000 take 40, 2,000 take 84 (key_filter_limits.h says why).
std::vector<std::string> key_filter_parameters(const std::vector<std::string>& keys) {
  std::vector<std::string> params;
  std::string current;  // the open parameter's keys, without its quotes
  bool open = false;
  for (const auto& k : keys) {
    if (k.find_first_of(",'") != std::string::npos)
      throw std::invalid_argument("key filter: the key '" + k +
                                  "' holds ',' or a quote, which separate and quote keys in the filter's parameters");
    if (k.size() + 2 > kKeyFilterParameterChars)
      throw std::invalid_argument("key filter: the key '" + k.substr(0, 40) + "...' has " + std::to_string(k.size()) +
                                  " characters; a filter parameter holds at most " +
                                  std::to_string(kKeyFilterParameterChars - 2));
    if (open && current.size() + 1 + k.size() + 2 > kKeyFilterParameterChars) {
      params.push_back("'" + current + "'");
      open = false;
    }
    if (open)
      current += "," + k;
    else
      current = k;
    open = true;
  }
  if (open) params.push_back("'" + current + "'");
  return params;
}

std::vector<std::string> key_filter_keys(const std::vector<std::string>& parameters) {
  std::vector<std::string> keys;
  for (std::string_view v : parameters) {
    if (v.size() >= 2 && v.front() == '\'' && v.back() == '\'') v = v.substr(1, v.size() - 2);
    for (std::size_t start = 0;;) {
      const std::size_t comma = v.find(',', start);
      keys.emplace_back(v.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  return keys;
}

std::string key_filter_too_large(const std::vector<std::string>& parameters, std::size_t keys) {
  if (parameters.size() <= kKeyFilterMaxParameters) return {};
  return std::to_string(keys) + " keys take " + std::to_string(parameters.size()) +
         " filter parameters; remote Fast DDS writers parse at most " + std::to_string(kKeyFilterMaxParameters) +
         " and would send every key's samples (put fewer robots in one process: controller.robots_per_process)";
}

bool KeyFilter::evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const {
  return matches(payload.data, payload.length);
}

ReturnCode KeyFilterFactory::create_content_filter(const char*, const char*, const fdds::TopicDataType*, const char*,
                                                   const ParameterSeq& params, fdds::IContentFilter*& instance) {
  std::vector<std::string> parameters;
  for (fdds::LoanableCollection::size_type i = 0; i < params.length(); ++i) parameters.emplace_back(params[i]);
  std::vector<std::string> keys = key_filter_keys(parameters);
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
