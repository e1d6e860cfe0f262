// Recording and replay over DDS, in real multi-process runs on this test's domain. One stuck
// episode is recorded once (the corner world: robot_1 driven into the north-east corner wedges;
// sim, intervention service, a driver answering its frames, and `usar_record`):
// - the MCAP file, opened with @mcap/core and decoded with @foxglove/omgidl-serialization
//   (usar_mcap_inspect), holds exactly the samples an independent DDS reader saw during the
//   same run while both were matched: the same count per topic, the same (writer, sequence
//   number) pairs, the same CDR bytes and the same decoded content (tick, robot);
// - replayed (`usar_replay`) into a fresh intervention service, it raises the same stuck alert
//   (recogniser, robot, tick, sim time, message); replaying the recording without the driver's
//   commands, the control case, raises none, so the alert comes from the replayed inputs.
#include <gtest/gtest.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

const std::string kCornerWorld = testing::source_dir() + "/intervention/tests/data/corner_world.yaml";
/// What the intervention service writes: left out of a replay that reruns it.
const std::string kServiceOutputs = "rt/usar/alerts,rt/usar/alerts/progress,rt/usar/attention,rt/usar/intervention/replies";

std::string hex(const std::string& bytes) {
  static const char* d = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (unsigned char c : bytes) {
    out.push_back(d[c >> 4]);
    out.push_back(d[c & 15]);
  }
  return out;
}

std::string guid_of(const eprosima::fastdds::dds::SampleInfo& info) {
  std::ostringstream s;
  s << info.sample_identity.writer_guid();
  return s.str();
}

/// One sample as a reader saw it: its bytes and the fields the test compares after decoding.
struct Seen {
  std::string cdr_hex;
  std::string tick;
  std::string robot;
};
using SampleKey = std::tuple<std::string, std::string, std::uint64_t>;  // topic, writer, sequence (low 32 bits)

/// An independent DDS reader of the topics compared: every sample with its bytes (RawCdr).
class Witness {
 public:
  explicit Witness(const Profile& p) : participant_(p.dds, p.qos, p.time_scale(), "witness") {
    add<msg::SensorFrame_PubSubType>(dds::topic::kSensors, [](const msg::SensorFrame_& m) {
      return std::make_pair(std::to_string(m.tick()), m.robot_id());
    });
    add<msg::SimClock_PubSubType>(dds::topic::kClock, [](const msg::SimClock_& m) {
      return std::make_pair(std::to_string(m.tick()), std::string());
    });
    add<msg::SimRobotState_PubSubType>(dds::topic::kSimRobotState, [](const msg::SimRobotState_& m) {
      return std::make_pair(std::to_string(m.tick()), m.robot_id());
    });
    add<msg::VelocityCommand_PubSubType>(dds::topic::kCmdVel, [](const msg::VelocityCommand_& m) {
      return std::make_pair(std::to_string(m.tick()), m.robot_id());
    });
    add<msg::Alert_PubSubType>(dds::topic::kAlerts, [](const msg::Alert_& m) {
      return std::make_pair(std::to_string(m.raised_tick()), m.robot_id());
    });
  }
  std::map<SampleKey, Seen> seen() const {
    std::lock_guard<std::mutex> l(m_);
    return seen_;
  }
  static std::vector<std::string> topics() {
    return {std::string(dds::topic::kSensors), std::string(dds::topic::kClock), std::string(dds::topic::kSimRobotState),
            std::string(dds::topic::kCmdVel), std::string(dds::topic::kAlerts)};
  }

 private:
  template <class PubSubT, class Fields>
  void add(std::string_view topic, Fields fields) {
    using R = dds::Reader<dds::RawCdr<PubSubT>>;
    typename R::Options o;
    QosRole role = participant_.roles().get(dds::Participant::info(topic).role);
    role.history_depth = std::max(role.history_depth, 256);  // as deep as the recorder's
    o.role = role;
    o.on_sample = [this, topic, fields](const typename R::Msg& m, const typename R::Info& info) {
      const auto [tick, robot] = fields(m);
      std::lock_guard<std::mutex> l(m_);
      seen_[{std::string(topic), guid_of(info), dds::sequence_of(info) & 0xffffffffu}] = Seen{hex(m.cdr), tick, robot};
    };
    readers_.push_back(std::make_shared<R>(participant_, topic, o));
  }

  dds::Participant participant_;
  mutable std::mutex m_;
  std::map<SampleKey, Seen> seen_;
  std::vector<std::shared_ptr<void>> readers_;
};

/// Answers each frame of every robot: robot_1 forward (into the corner), the others stand.
class Driver {
 public:
  explicit Driver(dds::Participant& p) : writer_(p, dds::topic::kCmdVel) {
    dds::Reader<msg::SensorFrame_PubSubType>::Options o;
    o.on_sample = [this](const msg::SensorFrame_& f, const auto&) {
      msg::VelocityCommand_ c;
      c.robot_id(f.robot_id());
      c.tick(f.tick());
      c.stamp(f.stamp());
      c.linear(f.robot_id() == "robot_1" ? 0.3 : 0.0);
      writer_.write(c);
    };
    reader_ = std::make_unique<dds::Reader<msg::SensorFrame_PubSubType>>(p, dds::topic::kSensors, o);
  }

 private:
  dds::Writer<msg::VelocityCommand_PubSubType> writer_;
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> reader_;
};

struct Alerts {
  dds::Participant participant;
  Latest<msg::Alert_PubSubType> alerts;
  Alerts(const Profile& p, const std::string& name)
      : participant(p.dds, p.qos, p.time_scale(), name),
        alerts(participant, dds::topic::kAlerts, [](const msg::Alert_& a) { return std::to_string(a.alert_id()); }) {}
  std::optional<msg::Alert_> stuck() const {
    for (const auto& [id, a] : alerts.all())
      if (a.recogniser() == "stuck" && a.robot_id() == "robot_1") return a;
    return std::nullopt;
  }
};

std::string logs(std::initializer_list<Process*> ps) {
  std::string out;
  for (Process* p : ps) out += "\n--- " + p->log_path() + " ---\n" + p->output();
  return out;
}

/// The recorded episode, shared by the tests (recorded once).
struct Episode {
  std::unique_ptr<testing::TempDir> dir;
  std::string profile;
  std::string mcap;
  std::map<SampleKey, Seen> witnessed;
  std::optional<msg::Alert_> live_stuck;
  std::string failure;  ///< why recording failed, if it did
};

Episode& episode() {
  static Episode e = [] {
    Episode r;
    r.dir = std::make_unique<testing::TempDir>("usar_record_replay");
    r.profile = (*r.dir / "corner.yaml").string();
    // Reliable sensors and clock: an independent reader and the recorder must see the same samples.
    std::ofstream(r.profile) << "extends: " << testing::source_dir() << "/config/default.yaml\n"
                             << "hmi: {foxglove: {enabled: false}, http: {enabled: false}}\n"
                             << "world: {source: file, file: " << kCornerWorld << "}\n"
                             << "sim: {clock: {speed: 2.0}}\n"
                             << "qos: {sensor: {reliability: reliable}, clock: {reliability: reliable}}\n"
                             << "intervention: {journal_path: " << (*r.dir / "live.journal").string() << "}\n";
    r.mcap = (*r.dir / "episode.mcap").string();
    const Profile p = load_profile(r.profile);
    Alerts obs(p, "record_observer");
    Witness witness(p);
    Driver driver(obs.participant);
    Process rec("record", "usar_record", {"--out", r.mcap, "--no-viz", "--profile", r.profile});
    // The recorder's readers exist once it says so; the sim starts after them and the witness.
    if (!wait_until([&] { return rec.output().find("recording ") != std::string::npos; }, kEventDeadline)) {
      r.failure = "the recorder never started" + logs({&rec});
      return r;
    }
    Process iv("record_intervention", "usar_intervention", {"--profile", r.profile});
    Process sim("record_sim", "usar_sim", {"--profile", r.profile});
    const bool raised = wait_until([&] { return obs.stuck().has_value(); }, 2 * kEventDeadline);
    r.live_stuck = obs.stuck();
    const int sim_rc = sim.stop();
    const int iv_rc = iv.stop();
    const int rec_rc = rec.stop(10s);
    r.witnessed = witness.seen();
    if (!raised || sim_rc != 0 || iv_rc != 0 || rec_rc != 0)
      r.failure = "live run: stuck raised " + std::to_string(raised) + ", exit codes sim " + std::to_string(sim_rc) +
                  " intervention " + std::to_string(iv_rc) + " recorder " + std::to_string(rec_rc) +
                  logs({&sim, &iv, &rec});
    return r;
  }();
  return e;
}

TEST(Recording, HoldsExactlyTheSamplesADdsReaderSawByteForByteAndDecodesWithFoxgloveLibraries) {
  Episode& e = episode();
  ASSERT_TRUE(e.failure.empty()) << e.failure;
  const std::string dump = (*e.dir / "episode.jsonl").string();
  Process inspect("inspect", "usar_mcap_inspect", {e.mcap, "--dump", dump});
  ASSERT_EQ(inspect.wait(60s), 0) << logs({&inspect});
  const auto summary = nlohmann::json::parse(inspect.output().substr(inspect.output().find('{')));
  std::cout << "[ measured ] " << summary["messages"] << " messages, " << summary["bytes"] << " bytes, "
            << summary["sim_seconds"] << " s of sim time\n";

  std::map<SampleKey, Seen> recorded;
  std::map<std::string, std::uint64_t> dumped_bytes;  // per topic, the CDR bytes of its samples in the file
  std::ifstream in(dump);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const std::string topic = j["topic"];
    dumped_bytes[topic] += j["cdr_hex"].get<std::string>().size() / 2;
    const auto& m = j["message"];
    Seen s{j["cdr_hex"], "", m.contains("robot_id") ? m["robot_id"].get<std::string>() : ""};
    if (m.contains("tick")) s.tick = m["tick"].get<std::string>();
    if (m.contains("raised_tick")) s.tick = m["raised_tick"].get<std::string>();
    recorded[{topic, j["writer"], j["sequence"].get<std::uint64_t>()}] = s;
  }
  // Per writer, the sequence numbers both readers were matched for: the witness and the
  // recorder discover the sim's writers at slightly different moments (volatile samples sent
  // before a reader matched never reach it), so the first few may be in one and not the other.
  struct Range {
    std::uint64_t lo = UINT64_MAX, hi = 0;
    void add(std::uint64_t s) { lo = std::min(lo, s), hi = std::max(hi, s); }
  };
  std::map<std::pair<std::string, std::string>, Range> witnessed_range, recorded_range;
  for (const auto& [k, s] : e.witnessed) witnessed_range[{std::get<0>(k), std::get<1>(k)}].add(std::get<2>(k));
  for (const auto& [k, s] : recorded) recorded_range[{std::get<0>(k), std::get<1>(k)}].add(std::get<2>(k));
  auto in_both = [&](const SampleKey& k) {
    const std::pair<std::string, std::string> w{std::get<0>(k), std::get<1>(k)};
    if (!witnessed_range.count(w) || !recorded_range.count(w)) return false;
    const auto lo = std::max(witnessed_range[w].lo, recorded_range[w].lo);
    const auto hi = std::min(witnessed_range[w].hi, recorded_range[w].hi);
    return std::get<2>(k) >= lo && std::get<2>(k) <= hi;
  };
  // Only the start may differ (whichever reader discovered the sim first): once both are matched,
  // neither may miss a sample to the end.
  auto after_both = [&](const SampleKey& k) {
    const std::pair<std::string, std::string> w{std::get<0>(k), std::get<1>(k)};
    return witnessed_range.count(w) && recorded_range.count(w) &&
           std::get<2>(k) > std::min(witnessed_range[w].hi, recorded_range[w].hi);
  };
  for (const auto& topic : Witness::topics()) {
    std::size_t in_file = 0, witnessed = 0, file_total = 0, witness_total = 0, late = 0;
    for (const auto& [k, s] : recorded)
      if (std::get<0>(k) == topic) ++file_total, in_file += in_both(k), late += after_both(k);
    for (const auto& [k, s] : e.witnessed)
      if (std::get<0>(k) == topic) ++witness_total, witnessed += in_both(k), late += after_both(k);
    EXPECT_GT(witnessed, 0u) << topic << ": the witness saw nothing (the comparison would be empty)";
    EXPECT_EQ(in_file, witnessed) << topic << ": samples in the file and seen by the witness, while both were matched";
    EXPECT_EQ(late, 0u) << topic << ": one reader has samples after the other's last: it missed the end";
    EXPECT_GE(witnessed * 2, witness_total) << topic << ": most of the episode is compared";
    std::cout << "[ measured ] " << topic << ": " << witnessed << " sample(s) both saw; the witness alone "
              << witness_total - witnessed << ", the recording alone " << file_total - in_file << "\n";
  }
  std::size_t mismatched = 0;
  for (const auto& [k, w] : e.witnessed) {
    if (!in_both(k)) continue;
    const auto it = recorded.find(k);
    if (it == recorded.end()) {
      if (++mismatched < 5) ADD_FAILURE() << std::get<0>(k) << " " << std::get<1>(k) << " #" << std::get<2>(k) << " not recorded";
      continue;
    }
    const Seen& r = it->second;
    if (r.cdr_hex != w.cdr_hex || r.tick != w.tick || r.robot != w.robot)
      if (++mismatched < 5)
        ADD_FAILURE() << std::get<0>(k) << " #" << std::get<2>(k) << ": recorded tick " << r.tick << " robot '" << r.robot
                      << "', seen tick " << w.tick << " robot '" << w.robot << "'"
                      << (r.cdr_hex != w.cdr_hex ? ", bytes differ" : "");
  }
  EXPECT_EQ(mismatched, 0u);
  EXPECT_TRUE(summary["problems"].empty()) << summary.dump(1);
  // The summary's bytes per topic (what docs/performance.md's stream table quotes) are the
  // samples' serialized bytes in the file.
  EXPECT_FALSE(dumped_bytes.empty());
  for (const auto& [topic, bytes] : dumped_bytes)
    EXPECT_EQ(summary["topics"][topic].value("cdr_bytes", std::uint64_t{0}), bytes) << topic;
  EXPECT_EQ(summary["topics"]["rt/usar/sensors"]["schema"], "usar_msgs::msg::dds_::SensorFrame_");
  EXPECT_EQ(summary["topics"]["rt/usar/sensors"]["encoding"], "omgidl");
}

/// Replays the episode into a fresh intervention service; returns its stuck alert for robot_1,
/// if one comes before the replay ends.
std::optional<msg::Alert_> replay_into_fresh_service(const Episode& e, const std::string& tag,
                                                     const std::string& exclude, std::string& log) {
  const Profile p = load_profile(e.profile);
  Alerts obs(p, tag + "_observer");
  Process iv(tag + "_intervention", "usar_intervention",
             {"--profile", e.profile, "--set", "intervention.journal_path=" + (*e.dir / (tag + ".journal")).string()});
  Process replay(tag + "_replay", "usar_replay",
                 {e.mcap, "--rate", "1", "--exclude", exclude, "--wait-for", "rt/usar/sensors", "--profile", e.profile});
  const int rc = replay.wait(std::chrono::duration_cast<std::chrono::milliseconds>(3 * kEventDeadline));
  // What the service still does with the last inputs: its reply to a probe would prove it, but
  // its alerts are all we read, so wait for the stuck alert itself (bounded).
  wait_until([&] { return obs.stuck().has_value(); }, exclude == kServiceOutputs ? kEventDeadline : 3s);
  const auto stuck = obs.stuck();
  EXPECT_EQ(rc, 0) << logs({&replay, &iv});
  EXPECT_EQ(iv.stop(), 0) << logs({&iv});
  log = logs({&replay, &iv});
  return stuck;
}

TEST(Replay, OfARecordedStuckEpisodeRaisesTheSameStuckAlertInAFreshInterventionService) {
  Episode& e = episode();
  ASSERT_TRUE(e.failure.empty()) << e.failure;
  ASSERT_TRUE(e.live_stuck);
  std::string log;
  const auto replayed = replay_into_fresh_service(e, "replay", kServiceOutputs, log);
  ASSERT_TRUE(replayed) << "no stuck alert from the replay" << log;
  EXPECT_EQ(replayed->kind(), e.live_stuck->kind());
  EXPECT_EQ(replayed->raised_tick(), e.live_stuck->raised_tick()) << log;
  EXPECT_EQ(dds::from_msg(replayed->raised_at()).ns, dds::from_msg(e.live_stuck->raised_at()).ns);
  EXPECT_EQ(replayed->message(), e.live_stuck->message());
  EXPECT_EQ(replayed->state(), msg::ALERT_RAISED);
  std::cout << "[ measured ] live and replayed stuck alert at tick " << replayed->raised_tick() << ": "
            << replayed->message() << "\n";

  // Control: without the recorded commands (the robot is never asked to move) nothing is stuck.
  std::string control_log;
  const auto control = replay_into_fresh_service(e, "replay_control", kServiceOutputs + ",rt/usar/cmd_vel", control_log);
  EXPECT_FALSE(control) << "a stuck alert without the commands: the alert above may not come from the replay"
                        << control_log;
}

}  // namespace
}  // namespace usar
