#pragma once

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace usar::dds {

/// Content filter class "USAR_KEY": passes samples whose *first member* is a
/// string equal to one of the filter parameters. Every per-robot type puts its
/// `@key string robot_id` first, so `robot_id = 'robot_1' OR ...` becomes a
/// byte comparison on the serialized payload, without TypeObjects (which Fast
/// DDS's built-in SQL filter needs and which would break Cyclone DDS interop).
///
/// Every Participant registers the factory, so Fast DDS writers filter on the
/// writer side: a controller process receives only its own robots' frames.
/// Writers of other vendors send everything; the reader still filters.
inline constexpr const char* kKeyFilterClass = "USAR_KEY";

// Fast DDS's filter interfaces have non-virtual destructors; instances are
// always deleted through their concrete type here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"

class KeyFilter final : public eprosima::fastdds::dds::IContentFilter {
 public:
  explicit KeyFilter(std::vector<std::string> keys) : keys_(std::move(keys)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& info, const GUID_t& reader) const override;
  /// The same test on raw CDR bytes (encapsulation header included).
  bool matches(const unsigned char* data, std::size_t size) const;
  std::vector<std::string> keys() const;
  /// Replaces the keys in place: Fast DDS may be evaluating this filter on its
  /// own threads while a reader changes its parameters.
  void set_keys(std::vector<std::string> keys);

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> keys_;
};

/// Filter parameters for `keys`: the keys in order, comma-separated, in as few quoted strings (as
/// the DDS filter grammar wants them) of at most 255 characters as they fit in, so that remote
/// Fast DDS writers parse the whole filter (common/dds/key_filter_limits.h). Throws
/// std::invalid_argument for a key that holds ',' or a quote or does not fit in one parameter.
std::vector<std::string> key_filter_parameters(const std::vector<std::string>& keys);

class KeyFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;
};

#pragma GCC diagnostic pop

/// The process-wide factory (stateless; shared by every participant).
KeyFilterFactory& key_filter_factory();

/// The filter expression for `count` parameters: "robot_id = %0 OR robot_id = %1 ...", each
/// parameter a list of keys (only USAR_KEY filters read it).
std::string key_filter_expression(std::string_view field, std::size_t count);

}  // namespace usar::dds
