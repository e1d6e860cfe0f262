#pragma once

#include <cstddef>
#include <string>
#include <vector>

// How a USAR_KEY filter's keys travel in its parameters (key_filter_parameters(), key_filter.h),
// and what Fast DDS 2.9.1's discovery can carry of them.
//
// Every DDS reader announces its filter to remote writers (a ContentFilterProperty in its
// DATA(r)), and a writer filters for it only if it parsed the whole announcement. One parameter
// per key broke at fleet scale: Fast DDS 2.9.1 parses at most 99 parameters in a remote reader's
// announcement (`num_parameters < 100`, hard-coded, whatever the participant's
// allocation().content_filter says: eProsima/Fast-DDS#3553), and a reader's own ContentFilteredTopic
// keeps at most 100. Beyond that the writer's participant drops the whole filter and sends the
// reader every key's samples: a controller process of 250 robots received all 1,000 robots' frames
// (issue 20; common/tests/key_filter_fleet_test.cpp). So the keys are packed, many to a parameter.

namespace usar::dds {

/// Characters one filter parameter may have: Fast DDS announces each in a `string_255`.
inline constexpr std::size_t kKeyFilterParameterChars = 255;
/// Parameters a remote Fast DDS 2.9.1 writer parses in a reader's filter (see above): with ids
/// like robot_1234, about 2,200 keys.
inline constexpr std::size_t kKeyFilterMaxParameters = 99;

/// The keys that `parameters` (from key_filter_parameters(): the keys in order, joined by ','
/// into as few quoted parameters of at most kKeyFilterParameterChars as they fit in) carry, in
/// order; an unquoted parameter is read as it is.
std::vector<std::string> key_filter_keys(const std::vector<std::string>& parameters);

/// Why a filter of `keys` keys in `parameters` would not reach remote writers whole (more than
/// kKeyFilterMaxParameters), or empty if it fits. Fast DDS would still create such a reader, and
/// announce it without its filter.
std::string key_filter_too_large(const std::vector<std::string>& parameters, std::size_t keys);

}  // namespace usar::dds
