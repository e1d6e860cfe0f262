// usar_bridge: the HMI bridge (operator API, aggregation, console, Foxglove) over DDS.
#include "system/node/node_main.h"
#include "hmi_bridge/node/bridge_node.h"

int main(int argc, char** argv) {
  return usar::node::run("hmi", [&] {
    const auto args = usar::node::parse_args(argc, argv,
        "usage: usar_bridge [--profile P] [--set key=value]... [--domain N] [--duration S]");
    const auto profile = usar::node::load(args);
    usar::node::install_signal_handlers();
    usar::bridge::BridgeNode node(profile);
    node.run(args.duration_s);
    return 0;
  });
}
