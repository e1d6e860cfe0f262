#include "common/journal/background_replacer.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "common/journal/journal.h"

namespace usar::journal {

BackgroundReplacer::BackgroundReplacer(std::string what, ReportFn report, WriteFn write,
                                       std::function<void()> on_settled)
    : what_(std::move(what)), report_(std::move(report)), write_(std::move(write)), on_settled_(std::move(on_settled)) {
  if (!write_)
    write_ = [this](const std::string& path, const std::string& bytes) {
      replace_atomically(path, bytes, false, what_);
    };
  thread_ = std::thread([this] { run(); });
}

BackgroundReplacer::~BackgroundReplacer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;  // the writer drains what is pending, then ends
  }
  wake_.notify_all();
  thread_.join();
}

void BackgroundReplacer::submit(const std::string& path, std::string bytes, std::uint64_t version) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++submitted_;
    auto [it, fresh] = pending_.try_emplace(path);
    if (fresh)
      it->second.oldest = submitted_;
    else
      ++coalesced_;  // the older content is superseded: the newer one's write settles both
    it->second.bytes = std::move(bytes);
    it->second.version = version;
  }
  wake_.notify_one();
}

void BackgroundReplacer::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = submitted_;
  progress_.wait(lock, [&] {
    const std::uint64_t oldest = oldest_unsettled();
    return oldest == 0 || oldest > target;
  });
}

std::uint64_t BackgroundReplacer::settled_version(const std::string& path) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = settled_.find(path);
  return it == settled_.end() ? 0 : it->second;
}

bool BackgroundReplacer::failing(const std::string& path) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failing_.count(path) > 0;
}

std::uint64_t BackgroundReplacer::writes_done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writes_done_;
}

std::uint64_t BackgroundReplacer::coalesced() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return coalesced_;
}

std::uint64_t BackgroundReplacer::oldest_unsettled() const {
  std::uint64_t oldest = in_flight_;
  for (const auto& [path, p] : pending_)
    if (oldest == 0 || p.oldest < oldest) oldest = p.oldest;
  return oldest;
}

void BackgroundReplacer::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || !pending_.empty(); });
    if (pending_.empty()) return;  // stopping, and nothing left to write
    // The file waiting longest goes first, so one file changing fast cannot starve the others.
    auto next = pending_.begin();
    for (auto it = pending_.begin(); it != pending_.end(); ++it)
      if (it->second.oldest < next->second.oldest) next = it;
    auto node = pending_.extract(next);
    in_flight_ = node.mapped().oldest;
    lock.unlock();
    std::string error;
    try {
      write_(node.key(), node.mapped().bytes);
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    const bool was_failing = failing_.count(node.key()) > 0;
    if (error.empty())
      failing_.erase(node.key());
    else
      failing_.insert(node.key());
    ++writes_done_;
    std::uint64_t& settled = settled_[node.key()];
    settled = std::max(settled, node.mapped().version);
    const bool report = report_ && (error.empty() == was_failing);  // a change: ok -> failing, or back
    lock.unlock();
    if (report) report_(node.key(), error);
    if (on_settled_) on_settled_();
    lock.lock();
    in_flight_ = 0;  // only now: flush() returns after the report and the wake-up
    progress_.notify_all();
  }
}

}  // namespace usar::journal
