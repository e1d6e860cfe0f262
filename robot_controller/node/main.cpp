// usar_controller: robot controllers (schemas, mediator) for one or more robots over DDS.
#include "system/node/node_main.h"
#include "robot_controller/node/controller_node.h"

int main(int argc, char** argv) {
  return usar::node::run("controller", [&] {
    const auto args = usar::node::parse_args(argc, argv,
        "usage: usar_controller --robots robot_1[,robot_2...] [--profile P] [--set key=value]... [--domain N] [--duration S]");
    const auto profile = usar::node::load(args);
    auto robots = args.robots.empty() ? profile.robot_ids() : args.robots;
    usar::node::install_signal_handlers();
    usar::controller::ControllerNode node(profile, robots);
    node.run(args.duration_s);
    return 0;
  });
}
