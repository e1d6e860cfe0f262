#include "trials/node/trial_runner.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include "common/dds/convert.h"
#include "common/dds/topics.h"
#include "sim_service/config/world_yaml.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/study_run.h"
#include "trials/core/trial_layer.h"

namespace usar::trials {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

TrialRunner::TrialRunner(const TrialSettings& settings, const TrialSpec& spec, int slot, int domain,
                         const std::atomic<bool>& interrupted, std::function<void(double)> on_sim_time)
    : settings_(settings), slot_(slot), domain_(domain), interrupted_(interrupted),
      on_sim_time_(std::move(on_sim_time)) {
  result_.spec = spec;
}

TrialResult TrialRunner::run() {
  t0_ = Clock::now();
  prepare();
  open_readers();
  if (settings_.record) start_recording();
  // The system, in the order it needs to come up (the sim waits for the controllers in lockstep).
  const TrialFiles files{layer_file_, settings_.study.operator_file, stats_file_, (dir_ / "trial_end_s").string(),
                         identities_};
  const std::vector<ProcessSpec> system = trial_system(result_.spec, profile_->robot_ids(), files);
  expected_peers_ = system.size();
  processes_ = std::make_unique<TrialProcesses>(system, settings_.bin, dir_);
  wait_until_finished();
  if (finished_) wait_past_end();
  // The operator closes its figures at the trial's end, not at its last look (which varies run to run).
  if (finished_) std::ofstream(dir_ / "trial_end_s") << std::to_string(result_.sim_s) << "\n";
  // The recorder first, while the system runs on: it records until the clock reaches the trial's
  // end (--trial-end), whatever it lagged, with the writers still there to repair what is in flight.
  if (recording_) recording_->stop(std::chrono::seconds(20));  // it finishes the file on SIGTERM
  processes_->stop();
  score_rows();
  finish();
  return result_;
}

// The recorder starts before the system and is ready (its readers exist) before the sim's first tick.
void TrialRunner::start_recording() {
  const fs::path file = fs::absolute(settings_.out / fs::path(trial_csv_file(result_.spec)).replace_extension(".mcap"));
  fs::create_directories(file.parent_path());
  process::ChildOptions o;
  o.argv = {(settings_.bin / "usar_record").string(), "--out", file.string(), "--no-viz", "--profile", layer_file_,
            "--trial-end", fs::absolute(dir_ / "trial_end_s").string()};
  if (identities_) o.argv.insert(o.argv.end(), {"--set", "dds.security.identity=" + identities_->recorder});
  o.working_dir = dir_.string();
  o.output = process::OutputMode::kFile;
  o.output_file = (dir_ / "recorder.log").string();
  recording_ = std::make_unique<process::ChildProcess>(o);
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  auto ready = [&] {
    std::ifstream log(o.output_file);
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    return text.find("recording ") != std::string::npos;
  };
  while (!ready()) {
    if (!recording_->running() || Clock::now() > deadline)
      throw std::runtime_error("usar_record did not start recording (" + o.output_file + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void TrialRunner::prepare() {
  const TrialSpec& t = result_.spec;
  dir_ = settings_.out / "logs" / t.id;
  fs::create_directories(dir_);
  // What this trial sets over the study's profile, as a profile layer every process loads.
  layer_file_ = fs::absolute(dir_ / "trial.yaml").string();
  TrialLayer layer = trial_layer(t, domain_, settings_.operator_every_ticks, settings_.security_dir);
  if (settings_.digest) {
    const fs::path digests = fs::absolute(settings_.out / "digests" / t.id);
    fs::create_directories(digests);
    layer.digest_dir = digests.string();
  }
  write_trial_layer(layer, fs::absolute(resolve_profile_path(settings_.study.profile)).string(), layer_file_);
  profile_.emplace(load_profile(layer_file_));
  if (!layer.digest_dir.empty()) digest_.open((fs::path(layer.digest_dir) / "runner.digest").string(), "runner");
  if (!settings_.security_dir.empty()) {
    // Each process of the trial with its own identity; the runner's reads ground truth.
    identities_ = trial_identities(settings_.controller_grants, profile_->robot_ids());
    profile_->dds.security.identity = identities_->runner;
  }
  stats_file_ = fs::absolute(dir_ / "operator_stats.yaml").string();
  world_ = sim::load_world(t.world_file);
  tick_s_ = profile_->sim.clock.tick_s;

  MetricsRecorder::Params mp;
  mp.coverage.range_m = profile_->sim.camera.identify_range_m;
  mp.coverage.fov_rad = profile_->sim.camera.fov_deg * M_PI / 180.0;
  recorder_.emplace(world_, mp);
  schedule_.emplace(SampleSchedule::Params{tick_s_, settings_.study.duration_s, settings_.study.sample_period_s,
                                           settings_.study.halting_coverage(t.level)});
  // Whole ticks, in tick order, whatever order the samples come in.
  // A robot's ticks may come late (its listener behind the others' under load), lost only once
  // the sim's writer kept kTruthLagTicks newer ones: waited for that long.
  truth_ticks_.emplace(profile_->robot_ids().size(), 1, dds::lockstep_qos::kTruthLagTicks);
}

void TrialRunner::open_readers() {
  // Given to the participant at its creation: it counts every authentication from the first.
  if (identities_) peers_ = std::make_unique<PeerAuthentication>(profile_->dds.security);
  participant_ = std::make_unique<dds::Participant>(profile_->dds, profile_->qos, profile_->time_scale(),
                                                    "usar_trials_" + std::to_string(slot_),
                                                    peers_ ? peers_->listener() : nullptr);
  // Durable in lockstep at both ends (the topic table): the sim starts once its writer has
  // matched this reader, but this side may match a moment later. The first ticks then come from
  // the writer's history (qos.state.history per robot); a volatile reader could miss them, and
  // the first row (coverage at 0 s) differed between runs of the same trial.
  if (!identities_) open_truth_reader();
  // Every version (the topic table keeps them in lockstep, for the controllers too).
  dds::Reader<msg::VictimRecord_PubSubType>::Options vo;
  vo.on_sample = [this](const msg::VictimRecord_& v, const auto&) { on_registry(v); };
  registry_reader_ = std::make_unique<dds::Reader<msg::VictimRecord_PubSubType>>(*participant_,
                                                                                 dds::topic::kVictimRegistry, vo);
  dds::Reader<msg::InteractionCounts_PubSubType>::Options io;
  io.on_sample = [this](const msg::InteractionCounts_& c, const auto&) { on_interactions(c); };
  interactions_reader_ = std::make_unique<dds::Reader<msg::InteractionCounts_PubSubType>>(
      *participant_, dds::topic::kInteractions, io);
  dds::Reader<msg::SimClock_PubSubType>::Options ko;
  ko.on_sample = [this](const msg::SimClock_& c, const auto&) { on_clock(c); };
  clock_reader_ = std::make_unique<dds::Reader<msg::SimClock_PubSubType>>(*participant_, dds::topic::kClock, ko);
}

// The sim leaves tick 0 once its ground truth has a reader (sim.clock.lockstep_truth_readers),
// so under DDS Security this one comes once the runner has authenticated every process of the
// trial and its other readers have their writers: the handshakes and key exchanges of the start
// have then had their time before tick 1 (secure_start_gate_open).
void TrialRunner::open_truth_reader() {
  dds::Reader<msg::GroundTruthRobot_PubSubType>::Options to;
  to.on_sample = [this](const msg::GroundTruthRobot_& g, const auto&) { on_truth(g); };
  truth_reader_ = std::make_unique<dds::Reader<msg::GroundTruthRobot_PubSubType>>(*participant_,
                                                                                  dds::topic::kTruthRobots, to);
}

bool TrialRunner::secure_start_gate_open() const {
  return peers_->authenticated() >= expected_peers_ && registry_reader_->matched() > 0 &&
         interactions_reader_->matched() > 0 && clock_reader_->matched() > 0;
}

void TrialRunner::on_truth(const msg::GroundTruthRobot_& g) {
  // Tick 0 is skipped: the sim republishes it while it waits for the controllers.
  if (g.tick() == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  started_ = true;
  if (g.tick() > newest_tick_) {
    newest_tick_ = g.tick();
    newest_tick_at_ = Clock::now();
  }
  if (finished_) return;
  for (const auto& [k, obs] :
       truth_ticks_->add(g.tick(), g.robot_id(), {g.robot_id(), dds::from_msg(g.pose()), g.commanded_linear()})) {
    for (const TruthObservation& o : obs) {
      recorder_->on_robot_tick(o.robot_id, o.pose, o.commanded_linear, tick_s_);
      if (digest_.on())
        digest_.record(k, "truth:" + o.robot_id,
                       lockstep::Digest().add(o.pose.x).add(o.pose.y).add(o.pose.theta).add(o.commanded_linear).value());
    }
    close_tick(k);
    if (finished_) break;
  }
}

// Metrics are taken at tick boundaries of the truth stream: once every robot's sample of tick
// k is here (WholeTicks hands them out in tick order), tick k has been observed and nothing
// later, so the rows and the halt are the same in every run of a deterministic trial.
void TrialRunner::close_tick(Tick k) {
  const SampleSchedule::Decision d = schedule_->close_tick(k, recorder_->coverage());
  if (d.take_sample) {
    result_.samples.push_back(recorder_->sample(d.sample_t_s));
    sample_ticks_.push_back(k);
  }
  if (d.finished) {
    finished_ = true;
    end_tick_ = k;
    result_.halted_on_coverage = d.halted_on_coverage;
    result_.sim_s = d.sim_s;
  }
}

void TrialRunner::on_registry(const msg::VictimRecord_& v) {
  std::lock_guard<std::mutex> lock(mutex_);
  const RegistryRecord r = dds::from_msg(v);
  RegistryEntry e;
  e.position = r.position;
  e.label = r.label;
  const Tick decided = tick_at(dds::decided_at(v), tick_s_);
  registry_.add(r.victim_id, decided, e);
  if (digest_.on())
    digest_.record(decided, "registry",
                   lockstep::Digest().add(r.victim_id).add(static_cast<int>(r.label)).add(r.position.x()).add(r.position.y()).value(),
                   std::to_string(r.victim_id) + ":" + std::to_string(static_cast<int>(r.label)));
}

void TrialRunner::on_interactions(const msg::InteractionCounts_& c) {
  std::map<std::string, std::uint64_t> by_kind;
  for (const auto& k : c.counts()) by_kind[k.kind()] += k.count();
  std::lock_guard<std::mutex> lock(mutex_);
  interactions_.add(tick_at(dds::from_msg(c.stamp()), tick_s_), c.total(), by_kind);
  if (digest_.on()) {
    lockstep::Digest d;
    d.add(c.operator_id()).add(c.total());
    for (const auto& [kind, n] : by_kind) d.add(kind).add(n);
    digest_.record(tick_at(dds::from_msg(c.stamp()), tick_s_), "interactions", d.value(),
                   c.operator_id() + " total " + std::to_string(c.total()));
  }
  recorder_->set_interactions(c.total(), std::move(by_kind));
}

void TrialRunner::on_clock(const msg::SimClock_& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  now_ = dds::from_msg(c.stamp());
  timeouts_ = c.lockstep_timeouts();
}

void TrialRunner::wait_until_finished() {
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::optional<std::string> failure = interrupted_ ? std::optional<std::string>("interrupted") : processes_->exited();
    if (!failure && std::chrono::duration<double>(Clock::now() - t0_).count() > settings_.study.trial_timeout_s)
      failure = timeout_failure(settings_.study.trial_timeout_s);
    if (!failure && identities_ && !truth_reader_ && secure_start_gate_open()) open_truth_reader();
    if (!failure && identities_) {
      bool started = false;
      SecureTrialHealth health;
      Tick tick = 0;
      double idle_s = 0.0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        started = started_;
        health.lockstep_timeouts = timeouts_;
        tick = newest_tick_;
        if (started_) idle_s = std::chrono::duration<double>(Clock::now() - newest_tick_at_).count();
      }
      if (!started) {
        std::vector<std::string> missing = peers_->not_authenticated();
        if (!truth_reader_)
          missing.push_back("(its ground-truth reader not opened yet: " + std::to_string(peers_->authenticated()) +
                            " of " + std::to_string(expected_peers_) + " processes authenticated, readers matched: registry " +
                            std::to_string(registry_reader_->matched()) + ", interactions " +
                            std::to_string(interactions_reader_->matched()) + ", clock " +
                            std::to_string(clock_reader_->matched()) + ")");
        failure = secure_start_failure(std::chrono::duration<double>(Clock::now() - t0_).count(), missing);
      } else {
        // A lockstep timeout under security: a peer that never converged; fail now, not at the
        // trial's timeout (each of its ticks would wait sim.clock.lockstep_timeout_s).
        failure = secure_trial_failure(health);
        if (!failure) failure = secure_stall_failure(idle_s, tick);
      }
    }
    if (failure) {
      result_.failed = true;
      result_.failure = *failure;
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    on_sim_time_(now_.seconds());
    if (finished_) {
      result_.lockstep_timeouts = timeouts_;
      result_.truth_ticks_incomplete = truth_ticks_->incomplete();
      result_.free_area_m2 = recorder_->free_area_m2();
      return;
    }
  }
}

// The sim starts tick k+1 only once every controller answered tick k and, at a decision tick, the
// operator reported it ready (each of its commands answered): a truth sample past the end tick says
// every decision up to the end was made. Only then is the system stopped, so the operator's figures
// (closed at the trial's end) are the same in every run, however loaded the machine; before, a run
// whose operator was stopped before its look at the end tick closed them at its previous look.
void TrialRunner::wait_past_end() {
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (newest_tick_ > end_tick_) return;
    }
    if (interrupted_ || processes_->exited() ||
        std::chrono::duration<double>(Clock::now() - t0_).count() > settings_.study.trial_timeout_s)
      return;  // the system is gone or out of time: what it decided up to now is all there is
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void TrialRunner::score_rows() {
  // Every record is here now: each row's victims, from what the registry said at that
  // row's tick (a record decided by then may have arrived after the row was taken), and its
  // interactions, from the counts as of that tick (the same reason).
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < result_.samples.size() && i < sample_ticks_.size(); ++i) {
    recorder_->score_victims(registry_.as_of(sample_ticks_[i]), result_.samples[i]);
    interactions_.apply_as_of(sample_ticks_[i], result_.samples[i]);
  }
}

void TrialRunner::finish() {
  // What the operator wrote at its exit (none if it did not get there: the trial failed then).
  SecureTrialHealth health{result_.lockstep_timeouts, result_.truth_ticks_incomplete};
  if (has_operator(result_.spec) && fs::exists(stats_file_)) {
    const OperatorStats stats = load_operator_stats(stats_file_);
    result_.operator_commands = stats.commands;
    result_.operator_activity = stats.activity;
    health.incomplete_views = stats.incomplete_views;
    health.unanswered = stats.unanswered;
  }
  // Under DDS Security a peer that never converged makes the robots do other things than in the
  // plain run: the trial fails with that reason and keeps no rows (docs/trials.md, "Secure trials").
  if (identities_ && !result_.failed) {
    std::ifstream log(dir_ / "intervention.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    health.intervention_incomplete_ticks = intervention_incomplete_ticks(text);
    if (const auto why = secure_trial_failure(health)) {
      result_.failed = true;
      result_.failure = *why;
    }
  }
  if (identities_ && result_.failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    result_.samples.clear();  // rows of a secure trial that failed would not be the plain run's
  }
  result_.wall_s = std::chrono::duration<double>(Clock::now() - t0_).count();
  if (!result_.failed && !settings_.keep_logs) fs::remove_all(dir_);
}

}  // namespace usar::trials
