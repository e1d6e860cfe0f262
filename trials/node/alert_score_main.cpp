// usar_alert_score: measures one kind of alert (default: stuck) against the
// simulation's ground truth (rt/usar/truth/robots: wedged) while a system
// runs on the same domain, and prints precision and recall per recogniser.
//
//   usar_alert_score [--kind stuck] [--drive] [--skip S] [--robots a,b] [--profile P] [--set k=v]... [--domain N]
//                    [--duration S]
//
// --drive: drive the --robots (default: every robot of the profile) with a
// blind random driver (trials/core/random_driver.h) instead of controllers.
// --skip S: ignore the first S seconds of sim time (truth and alerts), e.g.
// while DDS discovery completes: in lockstep the sim starts as soon as the
// robots' commands arrive, possibly before the intervention service sees frames.
// Output: a human-readable report and one machine-readable line per
// recogniser ("SCORE recogniser=... episodes=... detected=... alerts=... true=...").
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "system/node/node_main.h"
#include "trials/core/alert_score.h"
#include "trials/core/random_driver.h"

namespace {

namespace msg = usar_msgs::msg::dds_;
namespace udds = usar::dds;
using usar::SimTime;
using usar::Tick;

std::string secs(SimTime t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", t.seconds());
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  return usar::node::run("alert_score", [&] {
    std::string kind = "stuck";
    bool drive = false;
    double skip_s = 0.0;
    usar::node::Args args;
    usar::cli::ArgParser parser(
        "usage: usar_alert_score [--kind stuck] [--drive] [--skip S] [--robots a,b] [--profile P] [--set key=value]... "
        "[--domain N] [--duration S]");
    parser.option("--kind", "KIND", "the alert kind scored (default: stuck)", kind)
        .flag("--drive", "drive the robots (--robots, default all) with random commands", drive)
        .option("--skip", "S", "ignore the first S seconds of sim time", skip_s);
    usar::node::add_service_flags(parser, args);
    if (!parser.parse(argc, argv)) return 0;
    const auto profile = usar::node::load(args);
    usar::node::install_signal_handlers();
    const double tick_s = profile.sim.clock.tick_s;
    const std::vector<std::string> driven = drive ? (args.robots.empty() ? profile.robot_ids() : args.robots)
                                                  : std::vector<std::string>{};

    std::mutex m;
    std::map<std::string, std::vector<usar::trials::TruthSample>> truth;
    std::map<std::uint64_t, msg::Alert_> alerts;
    std::map<std::string, usar::trials::RandomDriver> drivers;
    for (const auto& id : driven)
      drivers.emplace(id, usar::trials::RandomDriver(usar::derive_seed(profile.world.generator.seed, id.c_str()),
                                                    profile.sim.robot.max_linear, profile.sim.robot.max_angular));
    Tick newest = 0;

    udds::Participant p(profile.dds, profile.qos, profile.time_scale(), "usar_alert_score");
    udds::Reader<msg::GroundTruthRobot_PubSubType>::Options to;
    to.on_sample = [&](const msg::GroundTruthRobot_& t, const auto&) {
      std::lock_guard<std::mutex> l(m);
      auto& series = truth[t.robot_id()];
      if (!series.empty() && t.tick() <= series.back().tick) return;
      series.push_back({t.tick(), SimTime::from_seconds(static_cast<double>(t.tick()) * tick_s), t.wedged()});
      newest = std::max(newest, t.tick());
    };
    udds::Reader<msg::GroundTruthRobot_PubSubType> truth_reader(p, udds::topic::kTruthRobots, to);
    udds::Reader<msg::Alert_PubSubType>::Options ao;
    ao.on_sample = [&](const msg::Alert_& a, const auto&) {
      std::lock_guard<std::mutex> l(m);
      alerts[a.alert_id()] = a;
    };
    udds::Reader<msg::Alert_PubSubType> alert_reader(p, udds::topic::kAlerts, ao);
    std::unique_ptr<udds::Writer<msg::VelocityCommand_PubSubType>> cmd_writer;
    std::unique_ptr<udds::Reader<msg::SensorFrame_PubSubType>> frames;
    if (drive) {
      cmd_writer = std::make_unique<udds::Writer<msg::VelocityCommand_PubSubType>>(p, udds::topic::kCmdVel);
      udds::Reader<msg::SensorFrame_PubSubType>::Options fo;
      fo.keys = driven;
      fo.on_sample = [&](const msg::SensorFrame_& f, const auto&) {
        std::lock_guard<std::mutex> l(m);
        auto it = drivers.find(f.robot_id());
        if (it == drivers.end()) return;
        const usar::Velocity v = it->second.command(udds::from_msg(f.stamp()));
        msg::VelocityCommand_ c;
        c.robot_id(f.robot_id());
        c.tick(f.tick());
        c.stamp(f.stamp());
        c.linear(v.linear);
        c.angular(v.angular);
        cmd_writer->write(c);
      };
      frames = std::make_unique<udds::Reader<msg::SensorFrame_PubSubType>>(p, udds::topic::kSensors, fo);
    }
    usar::node::wait_for_shutdown(args.duration_s);

    std::lock_guard<std::mutex> l(m);
    std::map<std::string, std::vector<usar::trials::AlertSpan>> by_recogniser;
    for (const auto& [id, a] : alerts) {
      if (a.kind() != kind) continue;
      usar::trials::AlertSpan s;
      s.id = id;
      s.robot_id = a.robot_id();
      s.raised = udds::from_msg(a.raised_at());
      if (a.state() == msg::ALERT_RESOLVED) s.resolved = udds::from_msg(a.resolved_at());
      by_recogniser[a.recogniser()].push_back(s);
    }
    if (by_recogniser.empty()) by_recogniser[kind] = {};
    std::cout << "alert score (" << kind << ") over " << secs(SimTime::from_seconds(static_cast<double>(newest) * tick_s))
              << " s of sim time, " << truth.size() << " robot(s)" << (drive ? ", random driver" : "") << "\n";
    for (const auto& [name, spans] : by_recogniser) {
      usar::trials::ScoreConfig sc;
      sc.from_s = skip_s;
      const usar::trials::Score s = usar::trials::score_alerts(truth, spans, tick_s, sc);
      char line[512];
      std::snprintf(line, sizeof line,
                    "%s: wedged episodes >= 1 s: %d, detected %d (recall %.3f; %d within 2 s; latency median %.1f s, "
                    "max %.1f s); alerts %zu, true %d (precision %.3f)",
                    name.c_str(), s.counted_episodes, s.detected_episodes, s.recall, s.timely_episodes,
                    s.median_latency_s, s.max_latency_s, s.alerts.size(), s.true_alerts, s.precision);
      std::cout << line << "\n";
      for (const auto& e : s.episodes) {
        if (e.counted && !e.detected)
          std::cout << "  missed: " << e.robot_id << " wedged " << secs(e.start) << " .. " << secs(e.end) << " s\n";
        if (e.counted && e.detected && e.latency_s > sc.timely_s)
          std::cout << "  late: " << e.robot_id << " wedged " << secs(e.start) << " .. " << secs(e.end)
                    << " s, alert #" << e.alert_id << " after " << e.latency_s << " s\n";
      }
      for (const auto& a : s.alerts)
        if (!a.true_positive)
          std::cout << "  false alarm: #" << a.alert.id << " " << a.alert.robot_id << " raised at "
                    << secs(a.alert.raised) << " s\n";
      std::cout << "SCORE recogniser=" << name << " episodes=" << s.counted_episodes
                << " detected=" << s.detected_episodes << " timely=" << s.timely_episodes
                << " alerts=" << s.alerts.size() << " true=" << s.true_alerts << "\n";
    }
    return 0;
  });
}
