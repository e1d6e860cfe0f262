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

#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "system/node/node_main.h"
#include "trials/core/alert_report.h"
#include "trials/core/alert_score.h"
#include "trials/core/random_driver.h"

namespace {

namespace msg = usar_msgs::msg::dds_;
namespace udds = usar::dds;
using usar::SimTime;
using usar::Tick;
using namespace usar::trials;

/// What a run showed: every robot's truth and the last version of every alert.
struct Observation {
  std::map<std::string, std::vector<TruthSample>> truth;
  std::vector<RaisedAlert> alerts;  ///< in alert id order
  Tick newest = 0;                  ///< the newest truth tick
};

/// Reads the truth and the alerts on the profile's domain and, with `drive`,
/// answers each sensor frame of the `driven` robots with a random driver's command.
class AlertWatch {
 public:
  AlertWatch(const usar::Profile& profile, bool drive, const std::vector<std::string>& driven)
      : tick_s_(profile.sim.clock.tick_s),
        participant_(profile.dds, profile.qos, profile.time_scale(), "usar_alert_score") {
    for (const auto& id : driven)
      drivers_.emplace(id, RandomDriver(usar::derive_seed(profile.world.generator.seed, id.c_str()),
                                        profile.sim.robot.max_linear, profile.sim.robot.max_angular));
    udds::Reader<msg::GroundTruthRobot_PubSubType>::Options to;
    to.on_sample = [this](const msg::GroundTruthRobot_& t, const auto&) { on_truth(t); };
    truth_reader_ = std::make_unique<udds::Reader<msg::GroundTruthRobot_PubSubType>>(participant_,
                                                                                     udds::topic::kTruthRobots, to);
    udds::Reader<msg::Alert_PubSubType>::Options ao;
    ao.on_sample = [this](const msg::Alert_& a, const auto&) { on_alert(a); };
    alert_reader_ = std::make_unique<udds::Reader<msg::Alert_PubSubType>>(participant_, udds::topic::kAlerts, ao);
    if (!drive) return;
    cmd_writer_ = std::make_unique<udds::Writer<msg::VelocityCommand_PubSubType>>(participant_, udds::topic::kCmdVel);
    udds::Reader<msg::SensorFrame_PubSubType>::Options fo;
    fo.keys = driven;
    fo.on_sample = [this](const msg::SensorFrame_& f, const auto&) { on_frame(f); };
    frames_ = std::make_unique<udds::Reader<msg::SensorFrame_PubSubType>>(participant_, udds::topic::kSensors, fo);
  }

  /// What has been seen so far.
  Observation observation() {
    std::lock_guard<std::mutex> l(mutex_);
    Observation o;
    o.truth = truth_;
    o.newest = newest_;
    for (const auto& [id, a] : alerts_) {
      RaisedAlert r;
      r.kind = a.kind();
      r.recogniser = a.recogniser();
      r.span.id = id;
      r.span.robot_id = a.robot_id();
      r.span.raised = udds::from_msg(a.raised_at());
      if (a.state() == msg::ALERT_RESOLVED) r.span.resolved = udds::from_msg(a.resolved_at());
      o.alerts.push_back(std::move(r));
    }
    return o;
  }

 private:
  void on_truth(const msg::GroundTruthRobot_& t) {
    std::lock_guard<std::mutex> l(mutex_);
    if (append_truth(truth_[t.robot_id()],
                     {t.tick(), SimTime::from_seconds(static_cast<double>(t.tick()) * tick_s_), t.wedged()}))
      newest_ = std::max(newest_, t.tick());
  }

  void on_alert(const msg::Alert_& a) {
    std::lock_guard<std::mutex> l(mutex_);
    alerts_[a.alert_id()] = a;
  }

  void on_frame(const msg::SensorFrame_& f) {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = drivers_.find(f.robot_id());
    if (it == drivers_.end()) return;
    const usar::Velocity v = it->second.command(udds::from_msg(f.stamp()));
    msg::VelocityCommand_ c;
    c.robot_id(f.robot_id());
    c.tick(f.tick());
    c.stamp(f.stamp());
    c.linear(v.linear);
    c.angular(v.angular);
    cmd_writer_->write(c);
  }

  const double tick_s_;
  std::mutex mutex_;  // guards what the callbacks write, below
  std::map<std::string, std::vector<TruthSample>> truth_;
  std::map<std::uint64_t, msg::Alert_> alerts_;
  std::map<std::string, RandomDriver> drivers_;
  Tick newest_ = 0;
  udds::Participant participant_;
  std::unique_ptr<udds::Reader<msg::GroundTruthRobot_PubSubType>> truth_reader_;
  std::unique_ptr<udds::Reader<msg::Alert_PubSubType>> alert_reader_;
  std::unique_ptr<udds::Writer<msg::VelocityCommand_PubSubType>> cmd_writer_;
  std::unique_ptr<udds::Reader<msg::SensorFrame_PubSubType>> frames_;
};

/// Scores every recogniser of `kind` in `o` and prints the report.
void print_scores(const Observation& o, const std::string& kind, double skip_s, double tick_s, bool drive) {
  std::cout << alert_report_header(kind, SimTime::from_seconds(static_cast<double>(o.newest) * tick_s),
                                   o.truth.size(), drive);
  for (const auto& [name, spans] : alerts_by_recogniser(o.alerts, kind)) {
    ScoreConfig sc;
    sc.from_s = skip_s;
    std::cout << alert_report(name, score_alerts(o.truth, spans, tick_s, sc), sc);
  }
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
    const std::vector<std::string> driven = drive ? (args.robots.empty() ? profile.robot_ids() : args.robots)
                                                  : std::vector<std::string>{};
    AlertWatch watch(profile, drive, driven);
    usar::node::wait_for_shutdown(args.duration_s);
    print_scores(watch.observation(), kind, skip_s, profile.sim.clock.tick_s, drive);
    return 0;
  });
}
