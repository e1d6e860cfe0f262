// usar_record_dds: the DDS side of `./usar record`. Reads every topic of the system (or the
// --topics named) with raw-CDR type support and writes each sample, as received, to stdout
// as recorder pipe frames (recorder/core/frames.h), stamped in sim time (SimStamper). The
// MCAP side (recorder/js/record.cjs) reads the pipe and writes the file.
#include <usar_idl/bundle.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <utility>

#include "common/core/log.h"
#include "recorder/core/frames.h"
#include "recorder/core/sim_stamper.h"
#include "recorder/node/dds_types.h"
#include "system/node/node_main.h"

namespace usar::recorder {
namespace {

/// Frames to stdout, one writer at a time; channels numbered per (topic, writer) on first use.
class PipeOut {
 public:
  PipeOut() { std::setvbuf(stdout, nullptr, _IOFBF, 1 << 20); }

  void hello(const nlohmann::json& j) { put(Hello{j.dump()}); }

  void on_change(const Received& r) {
    std::lock_guard<std::mutex> l(m_);
    if (failed_) return;
    const std::uint32_t ch = channel_locked(r);
    if (r.cdr == nullptr) {
      put_locked(InstanceChange{ch, r.sequence});
      ++changes_;
      return;
    }
    if (r.clock_ns) emit_locked(stamper_.on_clock(*r.clock_ns));
    Sample s;
    s.channel = ch;
    s.sequence = r.sequence;
    s.cdr = *r.cdr;
    emit_locked(stamper_.on_sample(std::move(s)));
    ++counts_[std::string(r.topic)];
    if (r.clock_ns) {
      std::fflush(stdout);
      clock_cv_.notify_all();  // the clock moved: a drain to the trial's end may be done
    }
  }

  /// Writes what is held and flushes; returns the samples written per topic.
  std::map<std::string, std::size_t> finish() {
    std::lock_guard<std::mutex> l(m_);
    emit_locked(stamper_.finish());
    std::fflush(stdout);
    return counts_;
  }
  std::size_t instance_changes() const { return changes_; }
  bool failed() const {
    std::lock_guard<std::mutex> l(m_);
    return failed_;
  }
  /// The newest sim time (ns) the clock announced, if any came.
  std::optional<std::uint64_t> clock_ns() const {
    std::lock_guard<std::mutex> l(m_);
    return stamper_.now();
  }
  /// Blocks until the clock has announced `end_ns` (sim ns) or later or the MCAP side is gone
  /// (true), or until `deadline` (false); woken by each clock sample, not by polling.
  bool wait_for_clock(std::uint64_t end_ns, std::chrono::steady_clock::time_point deadline) const {
    std::unique_lock<std::mutex> l(m_);
    return clock_cv_.wait_until(l, deadline, [&] {
      const std::optional<std::uint64_t> now = stamper_.now();
      return failed_ || (now && *now >= end_ns);
    });
  }

 private:
  std::uint32_t channel_locked(const Received& r) {
    auto key = std::make_pair(std::string(r.topic), r.writer);
    auto it = channels_.find(key);
    if (it != channels_.end()) return it->second;
    const auto id = static_cast<std::uint32_t>(channels_.size() + 1);
    const dds::TopicInfo* t = dds::find_topic(r.topic);
    put_locked(ChannelDef{id, key.first, t ? std::string(t->type) : std::string(), r.writer});
    channels_.emplace(std::move(key), id);
    return id;
  }
  void emit_locked(const std::vector<Sample>& samples) {
    for (const auto& s : samples) put_locked(s);
  }
  void put(const Frame& f) {
    std::lock_guard<std::mutex> l(m_);
    put_locked(f);
  }
  void put_locked(const Frame& f) {
    const std::string bytes = encode(f);
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size()) {
      failed_ = true;  // the MCAP side is gone
      clock_cv_.notify_all();
      node::request_shutdown();
    }
  }

  mutable std::mutex m_;
  mutable std::condition_variable clock_cv_;  ///< a clock sample came, or the pipe failed
  SimStamper stamper_;
  std::map<std::pair<std::string, std::string>, std::uint32_t> channels_;
  std::map<std::string, std::size_t> counts_;
  std::size_t changes_ = 0;
  bool failed_ = false;
};

// The trial's end (sim seconds) from `file` (usar_trials writes it when a trial ends), if it is there.
std::optional<std::uint64_t> trial_end_ns(const std::string& file) {
  std::ifstream in(file);
  double s = 0.0;
  if (file.empty() || !in || !(in >> s) || !std::isfinite(s) || s < 0.0) return std::nullopt;
  return static_cast<std::uint64_t>(std::llround(s * 1e9));
}

// At a stop request with --trial-end: records on until the clock has reached the trial's end, so a
// recorder that lags behind the system (it is one more reader, outside the lockstep barrier) has
// the whole trial before it stops; the trials runner stops it before the system, whose writers
// are then still there to repair what is in flight. At most kDrainLimit: a system that is gone
// sends nothing more.
constexpr std::chrono::seconds kDrainLimit{8};
void drain_to_trial_end(const PipeOut& out, const std::string& trial_end_file) {
  const std::optional<std::uint64_t> end = trial_end_ns(trial_end_file);
  if (!end) return;
  if (out.wait_for_clock(*end, std::chrono::steady_clock::now() + kDrainLimit)) return;
  const std::optional<std::uint64_t> now = out.clock_ns();
  log::warn("record") << "stopped before the trial's end (" << static_cast<double>(*end) / 1e9
                      << " s sim time): the clock reached "
                      << (now ? std::to_string(static_cast<double>(*now) / 1e9) + " s" : std::string("nothing"))
                      << " within " << kDrainLimit.count() << " s";
}

int record(int argc, char** argv) {
  node::Args args;
  std::vector<std::string> topics;
  std::string trial_end_file;
  cli::ArgParser parser(
      "usage: usar_record_dds [--topics t1,t2]... [--profile P] [--set key=value]... [--domain N] [--duration S]"
      " [--trial-end FILE]",
      "Writes every DDS sample of the system (or of --topics) to stdout as recorder pipe frames, in sim time.");
  node::add_service_flags(parser, args);
  parser.repeated("--topics", "t1,t2", "only these topics (names as in docs/topics.md)", topics);
  parser.option("--trial-end", "FILE",
                "at a stop request, if FILE names the trial's end (sim s), records on until the clock reaches it",
                trial_end_file);
  if (!parser.parse(argc, argv)) return 0;
  Profile profile = node::load(args);
  // Under DDS Security the recorder joins as `recorder` unless told otherwise (docs/security.md).
  if (profile.dds.security.enabled() && profile.dds.security.identity.empty()) profile.dds.security.identity = "recorder";
  std::vector<std::string> wanted;
  for (const auto& list : topics)
    for (auto& t : cli::split_list(list)) wanted.push_back(std::move(t));
  const bool every_topic = wanted.empty();
  if (every_topic) wanted = all_topics(profile);
  node::install_signal_handlers();
  std::signal(SIGPIPE, SIG_IGN);

  PipeOut out;
  // Where the bridge's Foxglove WebSocket is (the MCAP side records its /viz/* channels there).
  nlohmann::json foxglove = nullptr;
  if (profile.hmi.foxglove.enabled) {
    const std::string host = profile.hmi.foxglove.host == "0.0.0.0" ? "127.0.0.1" : profile.hmi.foxglove.host;
    foxglove = "ws://" + host + ":" + std::to_string(profile.hmi.foxglove.port);
  }
  nlohmann::json types = nlohmann::json::object();  // topic -> DDS type: every schema goes in the file
  for (const auto& t : wanted)
    if (const dds::TopicInfo* info = dds::find_topic(t)) types[t] = std::string(info->type);
  dds::Participant participant(profile.dds, profile.qos, profile.time_scale(), "usar_record");
  if (every_topic && participant.secure()) {
    // Every topic but those this identity's grant refuses (the recorder's: ground truth), found
    // with a reader that is dropped at once, before the pipe's hello names the topics; a topic
    // named with --topics must be recorded.
    std::vector<std::string> allowed;
    for (const auto& t : wanted) {
      try {
        make_tap(participant, t, [](const Received&) {});
        allowed.push_back(t);
      } catch (const std::runtime_error& e) {
        log::warn("record") << "not recorded: " << t << ": " << e.what();
        types.erase(t);
      }
    }
    wanted = std::move(allowed);
  }
  out.hello({{"idl", std::string(usar::idl::bundle())}, {"profile", profile.name}, {"topics", wanted},
             {"types", types}, {"foxglove", foxglove}});
  std::vector<std::unique_ptr<Tap>> taps;
  for (const auto& t : wanted)
    taps.push_back(make_tap(participant, t, [&out](const Received& r) { out.on_change(r); }));
  log::info("record") << "recording " << wanted.size() << " topic(s) on domain " << participant.domain();
  if (node::wait_for_shutdown(args.duration_s)) drain_to_trial_end(out, trial_end_file);
  taps.clear();  // no callback after this
  const auto counts = out.finish();
  std::size_t total = 0;
  for (const auto& [t, n] : counts) total += n;
  log::info("record") << total << " sample(s) on " << counts.size() << " topic(s), " << out.instance_changes()
                      << " instance change(s)";
  return out.failed() ? 1 : 0;
}

}  // namespace
}  // namespace usar::recorder

int main(int argc, char** argv) {
  return usar::node::run("record", [&] { return usar::recorder::record(argc, argv); });
}
