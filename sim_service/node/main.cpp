// usar_sim: the simulation service (Bullet world, sensors, clock) over DDS.
#include "system/node/node_main.h"
#include "sim_service/node/sim_node.h"

int main(int argc, char** argv) {
  return usar::node::run("sim", [&] {
    usar::node::Args args;
    std::string loop_probe;
    usar::cli::ArgParser parser("usage: usar_sim [--profile P] [--set key=value]... [--domain N] [--duration S] [--loop-probe FILE]");
    usar::node::add_service_flags(parser, args);
    parser.option("--loop-probe", "FILE",
                  "write each sensor frame's loop latency (frame written -> its velocity command read) to FILE "
                  "(CSV) when the sim stops (./usar bench loop)",
                  loop_probe);
    if (!parser.parse(argc, argv)) return 0;
    const auto profile = usar::node::load(args);
    usar::node::install_signal_handlers();
    usar::sim::SimNode node(profile, loop_probe);
    node.run(args.duration_s);
    return 0;
  });
}
