// The RTPS port mapping and the check of a domain's ports against the kernel's ephemeral range
// (common/core/rtps_ports.h): what a participant warns about and what the tests' domains avoid.
#include "common/core/rtps_ports.h"

#include <gtest/gtest.h>

namespace usar::rtps {
namespace {

const PortRange kLinuxDefault{32768, 60999};

TEST(RtpsPorts, TheWellKnownMapping) {
  EXPECT_EQ(discovery_multicast_port(0), 7400);
  EXPECT_EQ(discovery_multicast_port(136), 41400);  // the port of the CI failure
  EXPECT_EQ(domain_ports(1).first, 7650);
  EXPECT_EQ(domain_ports(1).last, 7899);
  EXPECT_EQ(domain_ports(232).last, 65649);
}

TEST(RtpsPorts, ParsesADomainAndNothingElse) {
  EXPECT_EQ(parse_domain("0"), 0);
  EXPECT_EQ(parse_domain("232"), 232);
  for (const char* bad : {"", "233", "-1", "abc", "12x", " 7", "7 ", "+7", "1e2"})
    EXPECT_FALSE(parse_domain(bad)) << "'" << bad << "'";
}

TEST(RtpsPorts, ParsesTheKernelsRange) {
  const auto r = parse_port_range("32768\t60999\n");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 32768);
  EXPECT_EQ(r->last, 60999);
  EXPECT_TRUE(parse_port_range(" 1024 65535"));
  for (const char* bad : {"", "32768", "60999 32768", "0 100", "1 70000", "a b", "1 2 3", "-5 10"})
    EXPECT_FALSE(parse_port_range(bad)) << "'" << bad << "'";
}

TEST(RtpsPorts, TheDomainsOutsideLinuxsDefaultRangeAre0To100And215To232) {
  for (int d = 0; d <= 232; ++d) {
    const bool outside = d <= 100 || d >= 215;
    EXPECT_EQ(ephemeral_overlap(d, kLinuxDefault).empty(), outside) << "domain " << d;
  }
}

TEST(RtpsPorts, TheWarningNamesThePortsTheRangeAndWhatToDo) {
  const std::string w = ephemeral_overlap(136, kLinuxDefault);
  EXPECT_NE(w.find("DDS domain 136's ports 41400-41649 lie in this host's ephemeral port range 32768-60999"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("discovery port 41400"), std::string::npos) << w;
  EXPECT_NE(w.find("use a domain in 0 .. 100 or 215 .. 232"), std::string::npos) << w;
  EXPECT_NE(w.find("net.ipv4.ip_local_reserved_ports=41400-41649"), std::string::npos) << w;
  // A range that starts on a domain's first port and one that covers everything.
  EXPECT_NE(ephemeral_overlap(10, PortRange{7400 + 250 * 10, 65535}).find("use a domain in 0 .. 9, or"),
            std::string::npos);
  EXPECT_NE(ephemeral_overlap(10, PortRange{1024, 65535}).find("use a domain in none with this range, or"),
            std::string::npos);
}

}  // namespace
}  // namespace usar::rtps
