// security_hostile_peer: an outsider on a secure domain (docs/security.md, "A peer that never
// answers its handshake"). A Fast DDS participant with DDS Security whose identity comes from a
// kit the system does not trust (another CA): it announces itself (its identity token is in
// clear) and creates no endpoint. A service that initiates the handshake with it (the one with
// the lower GUID prefix) sends its request and never gets a reply: this participant cannot
// validate the service's certificate and drops the request. The service's handshake never ends,
// which is what its stall watch reacts to. The outsider keeps announcing itself until SIGTERM,
// so every restarted service meets it again.
//
// Prints one line per event: "outsider <name> <guid prefix>" once, then "discovered '<name>'
// <prefix>", "authenticated ..." or "refused ...", "removed ..." as they come.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <cstdio>
#include <mutex>
#include <sstream>
#include <string>

#include "common/dds/participant.h"
#include "system/node/node_main.h"

namespace {

template <class Guid>
std::string prefix_of(const Guid& g) {
  std::ostringstream o;
  o << g.guidPrefix;
  return o.str();
}

void print_line(const std::string& line) {
  static std::mutex m;
  std::lock_guard<std::mutex> l(m);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// Prints what the outsider's participant sees (no status in the mask: it has no endpoints).
class Events : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const char* what = info.status == S::DISCOVERED_PARTICIPANT    ? "discovered"
                       : info.status == S::CHANGED_QOS_PARTICIPANT ? "changed"
                       : info.status == S::REMOVED_PARTICIPANT     ? "removed"
                                                                   : "dropped";
    print_line(std::string(what) + " '" + info.info.m_participantName.to_string() + "' " + prefix_of(info.info.m_guid));
  }
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    print_line(std::string(info.status == info.AUTHORIZED_PARTICIPANT ? "authenticated " : "refused ") +
               prefix_of(info.guid));
  }
};

}  // namespace

int main(int argc, char** argv) {
  return usar::node::run("hostile_peer", [&] {
    const auto args = usar::node::parse_args(
        argc, argv,
        "usage: security_hostile_peer --profile secure --set dds.security.dir=KIT --set dds.security.identity=NAME "
        "[--domain N] [--duration S]");
    const usar::Profile p = usar::node::load(args);
    if (!p.dds.security.enabled())
      throw std::runtime_error("security_hostile_peer needs a profile with dds.security.dir (an identity to announce)");
    usar::node::install_signal_handlers();
    const std::string name = "hostile_" + p.dds.security.identity;
    usar::dds::Participant participant(p.dds, p.qos, p.time_scale(), name);
    Events events;
    participant.native()->set_listener(&events, eprosima::fastdds::dds::StatusMask::none());
    print_line("outsider " + name + " " + prefix_of(participant.native()->guid()));
    usar::node::wait_for_shutdown(args.duration_s);
    participant.native()->set_listener(nullptr);
    return 0;
  });
}
