#pragma once

#include <map>
#include <mutex>
#include <string>

#include "common/dds/endpoint.h"

namespace usar::testing {

/// Keeps the latest sample of every instance (by `key(msg)`) of one topic.
/// For tests: they may read ground truth, services may not.
template <class PubSubT>
class Latest {
 public:
  using Msg = typename PubSubT::type;
  template <class KeyFn>
  Latest(dds::Participant& p, std::string_view topic, KeyFn key) {
    typename dds::Reader<PubSubT>::Options o;
    o.on_sample = [this, key](const Msg& m, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      latest_[key(m)] = m;
      ++count_[key(m)];
    };
    reader_ = std::make_unique<dds::Reader<PubSubT>>(p, topic, o);
  }
  bool has(const std::string& k) const {
    std::lock_guard<std::mutex> l(mutex_);
    return latest_.count(k) != 0;
  }
  Msg get(const std::string& k) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = latest_.find(k);
    return it == latest_.end() ? Msg{} : it->second;
  }
  std::size_t count(const std::string& k) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = count_.find(k);
    return it == count_.end() ? 0 : it->second;
  }
  std::map<std::string, Msg> all() const {
    std::lock_guard<std::mutex> l(mutex_);
    return latest_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Msg> latest_;
  std::map<std::string, std::size_t> count_;
  std::unique_ptr<dds::Reader<PubSubT>> reader_;
};

}  // namespace usar::testing
