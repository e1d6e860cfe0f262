// usar_record_perception: records what the intervention service perceives of
// robots (sensor frames and velocity commands, no ground truth) as CSV, one
// row per message in arrival order, for recogniser tests and bug reports:
//   F,<robot>,<tick>,<stamp_ns>,<x>,<y>,<theta>,<linear>,<angular>,<fiducial ids separated by ';'>
//   C,<robot>,<tick>,<linear>,<angular>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>

#include "common/core/log.h"
#include "common/dds/endpoint.h"
#include "system/node/node_main.h"
#include "intervention/node/intervention_convert.h"

int main(int argc, char** argv) {
  namespace msg = usar_msgs::msg::dds_;
  return usar::node::run("record_perception", [&] {
    const auto args = usar::node::parse_args(
        argc, argv,
        "usage: usar_record_perception OUT.csv [--robots a,b] [--profile P] [--set key=value]... [--domain N] "
        "[--duration S]");
    if (args.positional.size() != 1) throw std::invalid_argument("expected one output file (OUT.csv)");
    const auto profile = usar::node::load(args);
    usar::node::install_signal_handlers();
    std::ofstream out(args.positional[0]);
    if (!out) throw std::runtime_error("cannot write '" + args.positional[0] + "'");
    std::mutex m;
    auto wanted = [&](const std::string& id) {
      return args.robots.empty() || std::find(args.robots.begin(), args.robots.end(), id) != args.robots.end();
    };
    usar::dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "usar_record_perception");
    usar::dds::Reader<msg::SensorFrame_PubSubType>::Options fo;
    fo.on_sample = [&](const msg::SensorFrame_& f, const auto&) {
      if (!wanted(f.robot_id())) return;
      const usar::intervention::FrameInput in = usar::intervention::from_msg(f);
      char buf[256];
      std::snprintf(buf, sizeof buf, "F,%s,%llu,%lld,%.9g,%.9g,%.9g,%.9g,%.9g,", in.robot_id.c_str(),
                    static_cast<unsigned long long>(in.tick), static_cast<long long>(in.stamp.ns), in.pose.x,
                    in.pose.y, in.pose.theta, in.linear, in.angular);
      std::string row = buf;
      for (std::size_t i = 0; i < in.fiducials.size(); ++i) row += (i ? ";" : "") + std::to_string(in.fiducials[i]);
      std::lock_guard<std::mutex> l(m);
      out << row << "\n";
    };
    usar::dds::Reader<msg::SensorFrame_PubSubType> frames(p, usar::dds::topic::kSensors, fo);
    usar::dds::Reader<msg::VelocityCommand_PubSubType>::Options co;
    co.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
      if (!wanted(c.robot_id())) return;
      char buf[160];
      std::snprintf(buf, sizeof buf, "C,%s,%llu,%.9g,%.9g", c.robot_id().c_str(),
                    static_cast<unsigned long long>(c.tick()), c.linear(), c.angular());
      std::lock_guard<std::mutex> l(m);
      out << buf << "\n";
    };
    usar::dds::Reader<msg::VelocityCommand_PubSubType> commands(p, usar::dds::topic::kCmdVel, co);
    usar::node::wait_for_shutdown(args.duration_s);
    std::lock_guard<std::mutex> l(m);
    out.flush();
    return 0;
  });
}
