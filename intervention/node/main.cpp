// usar_intervention: the intervention alert service over DDS.
#include "system/node/node_main.h"
#include "intervention/node/intervention_node.h"

int main(int argc, char** argv) {
  return usar::node::run("intervention", [&] {
    const auto args = usar::node::parse_args(argc, argv,
        "usage: usar_intervention [--profile P] [--set key=value]... [--domain N] [--duration S]");
    const auto profile = usar::node::load(args);
    usar::node::install_signal_handlers();
    usar::intervention::InterventionNode node(profile);
    node.run(args.duration_s);
    return 0;
  });
}
