#pragma once

#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/dds/endpoint.h"
#include "common/dds/peer_authentication.h"
#include "common/lockstep/tick_digest.h"
#include "common/lockstep/whole_ticks.h"
#include "sim_service/core/world.h"
#include "system/profile/profile.h"
#include "trials/core/metrics.h"
#include "trials/core/sample_schedule.h"
#include "trials/core/study.h"
#include "trials/core/trial_security.h"
#include "trials/node/trial_processes.h"

namespace usar::trials {

/// What every trial of a study shares.
struct TrialSettings {
  StudyConfig study;             ///< its operator_file absolute
  std::filesystem::path out;     ///< the results folder (a trial's logs go to out/logs/<id>)
  std::filesystem::path bin;     ///< where the system's programs are
  bool keep_logs = false;        ///< keep the logs of trials that ran (failed trials keep theirs anyway)
  bool record = false;           ///< record the trial to MCAP (usar_record) beside its CSV
  bool digest = false;           ///< lockstep digests of each trial to out/digests/<trial>/ (usar_lockstep_diff)
  int operator_every_ticks = 5;  ///< the operator profile's decision period, ticks
  /// DDS Security (usar_trials --secure): the trials kit's folder, or empty (plain).
  std::string security_dir;
  /// The kit's controller identities (one per robot list of the study), with security.
  std::vector<ControllerGrant> controller_grants;
};

/// Which participants the runner's own participant discovered and authenticated (DDS Security),
/// by name: what a secure trial that never started reports. Attached before the processes start.
using PeerAuthentication = dds::PeerAuthentication;

/// One trial: the real system on its own DDS domain, in lockstep (trial_system),
/// with a profile layer (trial.yaml) every process loads. The runner reads
/// ground truth, the bridge's victim registry and interaction counts, and
/// takes a row at each sample period's truth-tick boundary until the trial halts.
class TrialRunner {
 public:
  /// Trial `spec` of parallel slot `slot`, on DDS domain `domain`; `interrupted`
  /// ends it early (failed); `on_sim_time` hears its sim seconds while it runs.
  TrialRunner(const TrialSettings& settings, const TrialSpec& spec, int slot, int domain,
              const std::atomic<bool>& interrupted, std::function<void(double)> on_sim_time);

  /// Runs the trial to its end and returns its rows, or why it failed. Throws
  /// std::runtime_error if it cannot be set up (e.g. an unreadable world file).
  TrialResult run();

 private:
  void prepare();
  void start_recording();
  void open_readers();
  void open_truth_reader();
  bool secure_start_gate_open() const;
  void on_truth(const usar_msgs::msg::dds_::GroundTruthRobot_& g);
  void on_registry(const usar_msgs::msg::dds_::VictimRecord_& v);
  void on_interactions(const usar_msgs::msg::dds_::InteractionCounts_& c);
  void on_clock(const usar_msgs::msg::dds_::SimClock_& c);
  void close_tick(Tick k);
  void wait_until_finished();
  void wait_past_end();
  void score_rows();
  void finish();

  template <class PubSub>
  using ReaderPtr = std::unique_ptr<dds::Reader<PubSub>>;

  const TrialSettings& settings_;
  const int slot_;
  const int domain_;
  const std::atomic<bool>& interrupted_;
  std::function<void(double)> on_sim_time_;
  TrialResult result_;
  std::chrono::steady_clock::time_point t0_;
  std::filesystem::path dir_;
  std::string layer_file_, stats_file_;
  std::optional<Profile> profile_;
  double tick_s_ = 0.0;
  sim::World world_;

  std::mutex mutex_;  // guards what the readers' callbacks write, below
  std::optional<MetricsRecorder> recorder_;
  std::optional<SampleSchedule> schedule_;
  std::optional<lockstep::WholeTicks<TruthObservation>> truth_ticks_;
  RegistryHistory registry_;        // every version of every record (the rows are scored from it at the end)
  InteractionHistory interactions_; // likewise the operator's interaction counts
  std::vector<Tick> sample_ticks_;  // the truth tick each row of result_.samples was taken at
  SimTime now_;
  std::uint64_t timeouts_ = 0;
  bool finished_ = false;  // halted on coverage or reached the duration
  bool started_ = false;   // a ground-truth sample past tick 0 arrived (the system left its start)
  Tick end_tick_ = 0;      // the truth tick the trial finished at
  Tick newest_tick_ = 0;   // the newest truth tick that arrived
  std::chrono::steady_clock::time_point newest_tick_at_;  // when it arrived (wall)
  /// usar_trials --digest: ground truth of each whole tick (the commands the sim applied and the
  /// poses), every registry version and interaction count at its tick (under mutex_).
  lockstep::DigestLog digest_;

  std::optional<TrialIdentities> identities_;  // under DDS Security
  std::unique_ptr<PeerAuthentication> peers_;  // under DDS Security; the participant's listener: outlives it
  std::unique_ptr<dds::Participant> participant_;
  std::size_t expected_peers_ = 0;             // the trial's processes (each a participant)
  ReaderPtr<usar_msgs::msg::dds_::GroundTruthRobot_PubSubType> truth_reader_;
  ReaderPtr<usar_msgs::msg::dds_::VictimRecord_PubSubType> registry_reader_;
  ReaderPtr<usar_msgs::msg::dds_::InteractionCounts_PubSubType> interactions_reader_;
  ReaderPtr<usar_msgs::msg::dds_::SimClock_PubSubType> clock_reader_;
  std::unique_ptr<TrialProcesses> processes_;
  std::unique_ptr<process::ChildProcess> recording_;  ///< usar_record, with --record
};

}  // namespace usar::trials
