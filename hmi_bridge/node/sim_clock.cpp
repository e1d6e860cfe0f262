#include "hmi_bridge/node/sim_clock.h"

namespace usar::bridge {

void SimClock::set(SimTime time, Tick tick) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    now_ = {time, tick};
    ns_ = time.ns;
  }
  cv_.notify_one();
}

SimClock::Now SimClock::now() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_;
}

SimTime SimClock::wait(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout);
  return now_.time;
}

}  // namespace usar::bridge
