// usar_sim: the simulation service (Bullet world, sensors, clock) over DDS.
#include "system/node/node_main.h"
#include "sim_service/node/sim_node.h"

int main(int argc, char** argv) {
  return usar::node::run("sim", [&] {
    const auto args = usar::node::parse_args(argc, argv,
        "usage: usar_sim [--profile P] [--set key=value]... [--domain N] [--duration S]");
    const auto profile = usar::node::load(args);
    usar::node::install_signal_handlers();
    usar::sim::SimNode node(profile);
    node.run(args.duration_s);
    return 0;
  });
}
