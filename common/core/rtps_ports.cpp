#include "common/core/rtps_ports.h"

#include <charconv>
#include <cctype>

namespace usar::rtps {

std::optional<int> parse_domain(std::string_view text) {
  int d = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), d);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || d < 0 || d > kMaxDomain)
    return std::nullopt;
  return d;
}

std::optional<PortRange> parse_port_range(std::string_view text) {
  int values[2] = {0, 0};
  std::size_t i = 0;
  for (int& v : values) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const auto [end, ec] = std::from_chars(text.data() + i, text.data() + text.size(), v);
    if (ec != std::errc() || end == text.data() + i) return std::nullopt;
    i = static_cast<std::size_t>(end - text.data());
  }
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i != text.size() || values[0] < 1 || values[1] > 65535 || values[0] > values[1]) return std::nullopt;
  return PortRange{values[0], values[1]};
}

std::string ephemeral_overlap(int domain, const PortRange& ephemeral) {
  const PortRange ports = domain_ports(domain);
  if (!ports.overlaps(ephemeral)) return {};
  // The domains whose whole block lies below or above the ephemeral range (0 .. 232 is RTPS's).
  const int below = (ephemeral.first - kPortBase) / kDomainGain - 1;
  int above = (ephemeral.last + 1 - kPortBase + kDomainGain - 1) / kDomainGain;
  std::string safe;
  if (below >= 0) safe = "0 .. " + std::to_string(below);
  if (above <= kMaxDomain) safe += (safe.empty() ? "" : " or ") + std::to_string(above) + " .. " + std::to_string(kMaxDomain);
  if (safe.empty()) safe = "none with this range";
  return "DDS domain " + std::to_string(domain) + "'s ports " + std::to_string(ports.first) + "-" +
         std::to_string(ports.last) + " lie in this host's ephemeral port range " + std::to_string(ephemeral.first) +
         "-" + std::to_string(ephemeral.last) +
         " (net.ipv4.ip_local_port_range): any process's outgoing socket can take one, and one that takes the "
         "discovery port " +
         std::to_string(discovery_multicast_port(domain)) +
         " stops discovery on this domain until it closes; use a domain in " + safe +
         ", or reserve the ports (net.ipv4.ip_local_reserved_ports=" + std::to_string(ports.first) + "-" +
         std::to_string(ports.last) + ")";
}

}  // namespace usar::rtps
