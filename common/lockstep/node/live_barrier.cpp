#include "common/lockstep/node/live_barrier.h"

#include <usar_idl/launchPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "common/core/log.h"
#include "common/core/params.h"
#include "common/dds/endpoint.h"
#include "common/dds/handle_key.h"
#include "common/lockstep/node/ready_topic.h"
#include "common/lockstep/protocol.h"

namespace usar::lockstep::node {

namespace msg = usar_msgs::msg::dds_;

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The liveness sources this class opens itself (the command readers are the sim's).
struct LiveBarrier::Sources {
  std::unique_ptr<ReadyReader> ready;  ///< with operators
  std::unique_ptr<dds::Reader<msg::ServiceState_PubSubType>> services;  ///< the launcher's word
};

LiveBarrier::LiveBarrier(dds::Participant& p, Settings settings, std::mutex& inbox_mutex,
                         std::condition_variable& inbox_cv, Answers answers, Stopping stopping)
    : settings_(std::move(settings)),
      inbox_mutex_(inbox_mutex),
      inbox_cv_(inbox_cv),
      answers_(std::move(answers)),
      stopping_(std::move(stopping)),
      barrier_(settings_.robots.size()),
      operator_gate_(settings_.operators, settings_.operator_every_ticks),
      sources_(std::make_unique<Sources>()) {
  if (operator_gate_.enabled()) {
    sources_->ready = std::make_unique<ReadyReader>(
        p,
        [this](const std::string& who, Tick k, const WriterKey& w) {
          {
            std::lock_guard<std::mutex> lock(inbox_mutex_);
            operator_gate_.ready(who, k);
            liveness_.answered_by(who, w);
          }
          inbox_cv_.notify_all();
        },
        [this](const WriterKey& w, bool matched) { on_writer(w, matched); });
  }
  // A supervised run (usar_launch): a controller the launcher saw die is gone at once, not only
  // once discovery drops its participant (dds.discovery.lease_s).
  dds::Reader<msg::ServiceState_PubSubType>::Options so;
  so.on_sample = [this](const msg::ServiceState_& st, const auto&) {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      for (const auto& r : st.robots()) liveness_.supervisor_says(r, st.state() == msg::SERVICE_RUNNING);
    }
    inbox_cv_.notify_all();
  };
  sources_->services = std::make_unique<dds::Reader<msg::ServiceState_PubSubType>>(p, dds::topic::kServiceStates, so);
}

LiveBarrier::~LiveBarrier() { sources_.reset(); }

std::function<void(const eprosima::fastdds::dds::SubscriptionMatchedStatus&)> LiveBarrier::command_match() {
  return [this](const eprosima::fastdds::dds::SubscriptionMatchedStatus& st) {
    on_writer(dds::handle_key(st.last_publication_handle), st.current_count_change > 0);
  };
}

void LiveBarrier::answered(std::size_t robot, const eprosima::fastrtps::rtps::InstanceHandle_t& writer) {
  if (robot < settings_.robots.size()) liveness_.answered_by(settings_.robots[robot], dds::handle_key(writer));
}

// Fast DDS's thread: a command or ready writer matched, or was lost.
void LiveBarrier::on_writer(const WriterKey& w, bool matched) {
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    liveness_.writer_matched(w, matched);
  }
  inbox_cv_.notify_all();
}

bool LiveBarrier::start(Tick k, double timeout_s) {
  barrier_.begin(k);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
  std::unique_lock<std::mutex> lock(inbox_mutex_);
  while (!stopping_()) {
    answers_(barrier_);
    if (barrier_.complete() || inbox_cv_.wait_until(lock, deadline) == std::cv_status::timeout) {
      answers_(barrier_);
      return barrier_.complete();
    }
  }
  return false;
}

bool LiveBarrier::operators_ready(Tick k) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  return operator_gate_.satisfied(k);
}

void LiveBarrier::wait(Tick k) {
  // Tick 0's answers are the start's (start()), unless it gave up on some.
  if (k != 0 || !barrier_.complete()) wait_commands(k);
  // Tick 0: the operators start with the run (their world, their readers), so as long as the controllers may.
  wait_operators(k, k == 0 ? start_timeout_s(settings_.timeout_s) : settings_.timeout_s);
}

// Waits under `lock` until `missing` (alive, gone) says the gate may open, by PeerWait's rule: as
// long as a missing peer is alive, `gone_timeout_s` for gone ones (kGoOn with some still missing:
// the caller counts it), and throws, naming `what`, for a live one silent for the wedged bound.
// kWait: the run is stopping.
template <class Missing, class What>
WaitVerdict LiveBarrier::wait_peers(std::unique_lock<std::mutex>& lock, double gone_timeout_s, const Missing& missing,
                                    const What& what) {
  PeerWait wait(gone_timeout_s, settings_.wedged_s);
  wait.begin(wall_s());
  while (!stopping_()) {
    const auto [alive, gone] = missing();
    const double now = wall_s();
    const WaitVerdict v = wait.decide(now, alive, gone);
    if (v == WaitVerdict::kWedged)
      throw std::runtime_error("lockstep wedged: " + what() + " for " + format_number(wait.waited_s(now)) +
                               " s while alive (sim.clock.lockstep_wedged_s: " + format_number(settings_.wedged_s) +
                               "); the run stops");
    if (v == WaitVerdict::kGoOn) return v;
    // Woken by every answer and every change of liveness; at the latest when the rule next may change.
    const double until = std::min(wait.next_check_s(now), now + 1.0);
    inbox_cv_.wait_for(lock, std::chrono::duration<double>(until - now + 1e-3));
  }
  return WaitVerdict::kWait;
}

// Every robot's command for tick `k`: as long as each missing robot's controller is alive;
// sim.clock.lockstep_timeout_s for one that is gone (counted).
void LiveBarrier::wait_commands(Tick k) {
  barrier_.begin(k);
  std::unique_lock<std::mutex> lock(inbox_mutex_);
  const std::vector<std::string>& robots = settings_.robots;
  auto missing = [&] {
    answers_(barrier_);
    std::size_t alive = 0, gone = 0;
    for (std::size_t i = 0; i < robots.size(); ++i)
      if (!barrier_.answered(i)) ++(liveness_.alive(robots[i]) ? alive : gone);
    return std::pair<std::size_t, std::size_t>{alive, gone};
  };
  auto what = [&] {
    std::string who;
    for (std::size_t i = 0; i < robots.size(); ++i)
      if (!barrier_.answered(i) && liveness_.alive(robots[i])) who += (who.empty() ? "" : ", ") + robots[i];
    return "no command for tick " + std::to_string(k) + " from " + who + "'s controller";
  };
  if (wait_peers(lock, settings_.timeout_s, missing, what) != WaitVerdict::kGoOn || barrier_.complete()) return;
  ++timeouts_;
  if (timeouts_ == 1 || timeouts_ % 100 == 0)
    log::warn("sim") << "lockstep tick " << k + 1 << " started without " << barrier_.missing()
                     << " robot(s)' commands for tick " << k << ", their controllers gone (" << timeouts_
                     << " timeouts so far)";
}

// At the operators' decision tick `k`, each one's report that it is ready (it has acted on k and
// its commands were applied): as long as it is alive; `gone_timeout_s` for one that is gone or
// never came (counted as a lockstep timeout).
void LiveBarrier::wait_operators(Tick k, double gone_timeout_s) {
  if (!operator_gate_.decision_tick(k)) return;
  std::unique_lock<std::mutex> lock(inbox_mutex_);
  auto missing = [&] {
    const int m = operator_gate_.missing(k);
    const int alive = operator_gate_.missing_alive(k, liveness_);
    return std::pair<std::size_t, std::size_t>{static_cast<std::size_t>(alive), static_cast<std::size_t>(m - alive)};
  };
  auto what = [&] { return "an operator has not reported tick " + std::to_string(k) + " ready"; };
  if (wait_peers(lock, gone_timeout_s, missing, what) != WaitVerdict::kGoOn || operator_gate_.satisfied(k)) return;
  ++timeouts_;
  ++operator_timeouts_;
  if (operator_timeouts_ == 1 || operator_timeouts_ % 100 == 0)
    log::warn("sim") << "lockstep tick " << k + 1 << " started without " << operator_gate_.missing(k)
                     << " operator(s) ready for tick " << k << ", gone (" << operator_timeouts_
                     << " operator timeouts so far)";
}

}  // namespace usar::lockstep::node
