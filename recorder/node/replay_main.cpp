// usar_replay_dds: the DDS side of `./usar replay`. Reads recorder pipe frames from stdin
// (recorder/js/replay.cjs sends them from an MCAP file, paced) and publishes each sample's
// CDR bytes unchanged on its topic, with the topic table's QoS.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <thread>

#include "common/core/log.h"
#include "common/core/overloaded.h"
#include "recorder/core/frames.h"
#include "recorder/node/dds_types.h"
#include "system/node/node_main.h"

namespace usar::recorder {
namespace {

int replay(int argc, char** argv) {
  node::Args args;
  std::vector<std::string> wait_for;
  double wait_s = 30.0;
  cli::ArgParser parser(
      "usage: usar_replay_dds [--wait-for TOPIC]... [--wait-timeout S] [--profile P] [--set key=value]... "
      "[--domain N]",
      "Publishes the samples of recorder pipe frames read from stdin on DDS, their CDR bytes unchanged.");
  node::add_service_flags(parser, args);
  parser.repeated("--wait-for", "TOPIC", "start only once a reader of TOPIC matched (repeatable)", wait_for)
      .option("--wait-timeout", "S", "how long to wait for those readers (default 30)", wait_s);
  if (!parser.parse(argc, argv)) return 0;
  const Profile profile = node::load(args);
  node::install_signal_handlers();
  dds::Participant participant(profile.dds, profile.qos, profile.time_scale(), "usar_replay");

  std::map<std::string, std::unique_ptr<Sink>> sinks;  // one writer per topic
  std::map<std::uint32_t, Sink*> channels;
  std::size_t written = 0, refused = 0;
  FrameDecoder decoder;
  auto start = [&] {
    for (const auto& t : wait_for) {
      auto it = sinks.find(t);
      if (it == sinks.end()) throw std::invalid_argument("--wait-for " + t + ": the recording has no such topic");
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
      while (it->second->matched() == 0 && std::chrono::steady_clock::now() < deadline && !node::shutdown_requested())
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (it->second->matched() == 0)
        throw std::runtime_error("no reader of " + t + " matched within " + std::to_string(wait_s) + " s");
    }
    std::fputc('R', stdout);  // ready: the MCAP side starts its clock now
    std::fflush(stdout);
  };
  char buf[1 << 16];
  while (!node::shutdown_requested()) {
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    if (n <= 0) break;  // the MCAP side finished
    decoder.feed(std::string_view(buf, static_cast<std::size_t>(n)));
    while (auto f = decoder.next()) {
      std::visit(Overloaded{
                     [&](const ChannelDef& c) {
                       auto& sink = sinks[c.topic];
                       if (!sink) sink = make_sink(participant, c.topic);
                       channels[c.id] = sink.get();
                     },
                     [&](const Sample& s) {
                       auto it = channels.find(s.channel);
                       if (it == channels.end())
                         throw std::runtime_error("sample on undefined channel " + std::to_string(s.channel));
                       if (it->second->write(s.cdr))
                         ++written;
                       else
                         ++refused;
                     },
                     [&](const Go&) { start(); },
                     [](const Hello&) {},
                     [](const InstanceChange&) {},
                 },
                 *f);
    }
  }
  for (auto& [t, s] : sinks) s->flush(5.0);
  log::info("replay") << written << " sample(s) published on " << sinks.size() << " topic(s)"
                      << (refused ? ", " + std::to_string(refused) + " refused (not their topic's type)" : "");
  return refused == 0 ? 0 : 1;
}

}  // namespace
}  // namespace usar::recorder

int main(int argc, char** argv) {
  return usar::node::run("replay", [&] { return usar::recorder::replay(argc, argv); });
}
