#include "hmi_bridge/core/command_inbox.h"

namespace usar::bridge {

void CommandInbox::push(IntakeItem item) {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool had_work = has_work();
    // A silent refusal only wakes an idle command thread (to count it), not once per refusal.
    wake = intake_.push(std::move(item), Clock::now()) != OperatorIntake::Outcome::kRefusedSilently || !had_work;
  }
  if (wake) work_.notify_one();
}

void CommandInbox::queue(IntakeItem item) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    intake_.queue(std::move(item));
  }
  work_.notify_one();
}

void CommandInbox::verdict(const Reply& r) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    verdicts_.push_back(r);
  }
  work_.notify_one();
}

void CommandInbox::status(const std::string& robot_id, const ParticipantKey& publisher) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = status_publisher_.find(robot_id);
    if (it != status_publisher_.end() && it->second == publisher) return;  // nothing the round would change
    status_publisher_[robot_id] = publisher;
    statuses_.emplace_back(robot_id, publisher);
  }
  work_.notify_one();
}

void CommandInbox::learn(KnowledgeUpdate u) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    knowledge_.push_back(std::move(u));
  }
  work_.notify_one();
}

std::optional<CommandInbox::Round> CommandInbox::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  work_.wait(lock, [&] { return stop_ || has_work(); });
  if (stop_) return std::nullopt;
  Round r;
  r.knowledge.swap(knowledge_);
  r.statuses.swap(statuses_);
  r.verdicts.swap(verdicts_);
  r.items = intake_.round();
  r.silent = intake_.take_silent_refusals();
  return r;
}

void CommandInbox::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_.notify_all();
}

std::size_t CommandInbox::waiting() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return knowledge_.size() + statuses_.size() + verdicts_.size() + intake_.waiting();
}

}  // namespace usar::bridge
