// security_hostile_peer: an outsider on a secure domain (docs/security.md, "A peer that never
// answers its handshake"). A Fast DDS participant with DDS Security whose identity comes from a
// kit the system does not trust (another CA): it announces itself (its identity token is in
// clear) and creates no endpoint. A service that initiates the handshake with it (the one with
// the lower GUID prefix) sends its request and never gets a reply: this participant cannot
// validate the service's certificate and drops the request. The service's handshake never ends,
// which is what its stall watch reacts to. The outsider keeps announcing itself until SIGTERM,
// so every restarted service meets it again.
//
// Prints "outsider <name> <guid prefix>" once, then each peer event as it comes (PeerLog:
// "discovered '<name>' <prefix>", "authenticated ...", "refused ...", "removed ...").
#include <cstdio>
#include <mutex>
#include <sstream>
#include <string>

#include "common/dds/participant.h"
#include "system/node/node_main.h"
#include "tests/support/peer_log.h"

namespace {

void print_line(const std::string& line) {
  static std::mutex m;
  std::lock_guard<std::mutex> l(m);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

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
    const usar::testing::PeerLog peers(participant, print_line);
    std::ostringstream guid;
    guid << participant.native()->guid().guidPrefix;
    print_line("outsider " + name + " " + guid.str());
    usar::node::wait_for_shutdown(args.duration_s);
    return 0;
  });
}
