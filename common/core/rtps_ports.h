#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace usar::rtps {

/// A closed range of UDP ports.
struct PortRange {
  int first = 0;
  int last = -1;
  bool contains(int port) const { return port >= first && port <= last; }
  bool overlaps(const PortRange& o) const { return first <= o.last && o.first <= last; }
};

/// The RTPS well-known port mapping (DDSI-RTPS 2.3, 9.6.1.1) that Fast DDS and Cyclone DDS both
/// use by default: port base 7400, domain gain 250, participant gain 2, offsets d0 0 (discovery
/// multicast), d1 10 (discovery unicast), d2 1 (user multicast), d3 11 (user unicast).
inline constexpr int kPortBase = 7400;
inline constexpr int kDomainGain = 250;

/// The highest domain id whose ports stay below 65,536 (participant 0's user unicast port, 7400 + 250 d + 11).
inline constexpr int kMaxDomain = 232;

/// A DDS domain id from text ("0" .. "232", nothing else): nothing when it is not one.
std::optional<int> parse_domain(std::string_view text);

/// The 250 ports of domain `domain`: every port a participant of it may bind by default.
constexpr PortRange domain_ports(int domain) {
  return {kPortBase + kDomainGain * domain, kPortBase + kDomainGain * domain + kDomainGain - 1};
}
/// The discovery multicast port, the one port every participant of the domain must bind.
constexpr int discovery_multicast_port(int domain) { return kPortBase + kDomainGain * domain; }

/// Parses the text of /proc/sys/net/ipv4/ip_local_port_range ("32768\t60999\n"); nothing when it
/// is not two ports in order.
std::optional<PortRange> parse_port_range(std::string_view text);

/// Empty when domain `domain`'s ports lie outside `ephemeral` (the kernel's range for sockets bound
/// to port 0 and outgoing connections); else why that is a problem and what to do, in one line.
/// A socket of any process that the kernel gave an ephemeral port holds it without SO_REUSEADDR,
/// so when it is the domain's discovery multicast port, no DDS participant of the domain can bind
/// it (Cyclone DDS: "failed to bind to ANY:<port>: address in use"; Fast DDS loses discovery).
std::string ephemeral_overlap(int domain, const PortRange& ephemeral);

}  // namespace usar::rtps
