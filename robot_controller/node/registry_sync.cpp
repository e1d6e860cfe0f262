#include "robot_controller/node/registry_sync.h"

#include <chrono>

#include "common/core/log.h"
#include "common/dds/convert.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

RegistrySync::RegistrySync(dds::Participant& participant, Wake& wake, const Profile& profile, HostedRobots& robots)
    : wake_(wake), profile_(profile), robots_(robots), lockstep_(profile.sim.clock.mode == sim::ClockMode::kLockstep) {
  dds::Reader<msg::WorldInfo_PubSubType>::Options wo;
  wo.on_data_ready = [this] { wake_.notify(); };
  world_reader_ = std::make_unique<dds::Reader<msg::WorldInfo_PubSubType>>(participant, dds::topic::kWorldInfo, wo);
  dds::Reader<msg::VictimRecord_PubSubType>::Options ro;
  ro.on_data_ready = [this] { wake_.notify(); };
  // In lockstep every version of a record, not only the newest (the topic table): each applies
  // at its own tick (a victim first seen and labelled moments later are two entries).
  // A disposal has a sequence number too (taken on this thread, in drain()).
  ro.on_instance_gone = [this](const auto& info) { gate_.on_record(dds::sequence_of(info)); };
  registry_reader_ =
      std::make_unique<dds::Reader<msg::VictimRecord_PubSubType>>(participant, dds::topic::kVictimRegistry, ro);
  lockstep::node::RegistryProgressReader::Options po;
  po.on_data_ready = [this] { wake_.notify(); };
  po.on_matched = [this](int) { wake_.notify(); };  // the bridge is here: a held first tick goes
  progress_reader_ = std::make_unique<lockstep::node::RegistryProgressReader>(participant, po);
}

void RegistrySync::drain() {
  dds::Reader<msg::WorldInfo_PubSubType>::Info wi;
  while (world_reader_->take_next(world_msg_, wi)) {
    robots_.set_arena(world_msg_.width(), world_msg_.height());
    log::debug("controller") << "arena " << world_msg_.width() << " x " << world_msg_.height() << " m";
  }
  dds::Reader<msg::VictimRecord_PubSubType>::Info ri;
  while (registry_reader_->take_next(registry_msg_, ri)) {
    gate_.on_record(dds::sequence_of(ri));
    const RegistryEntry e = dds::from_msg(registry_msg_);
    if (lockstep_) {
      // The tick the bridge decided the entry at (it stamps lockstep records with the tick of
      // the candidates that made them); applied kRegistryDelayTicks later (apply_due()).
      delay_.add(tick_at(dds::decided_at(registry_msg_), profile_.sim.clock.tick_s), e.victim_id, e);
    } else {
      for (auto& r : robots_) r->core->registry(e);
    }
  }
  lockstep::Progress progress;
  while (progress_reader_->take(progress)) gate_.on_progress(progress);
}

// The bridge is outside the sim's barrier, and a bridge that fell more than the delay behind (a
// busy machine) used to make an entry late, and that run differ from the others. Nothing to wait
// for until the bridge has reported once (no bridge: tests, tools; or one that has not received
// every robot's candidates yet). How long: RegistryWaitBudget.
void RegistrySync::await(Tick t) {
  if (!budget_.applies(t)) return;
  const Tick needed = t - lockstep::kRegistryDelayTicks;
  // Usually complete from the loop's own drain: then nothing more is taken here. (Complete means
  // every record decided by then has been taken, so none can be waiting in the reader.)
  if (gate_.complete_through(needed)) return;
  drain();
  if (gate_.covers_delayed(t, lockstep::kRegistryDelayTicks)) return;  // also a bridge that never reported
  budget_.waiting();
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kRegistryWaitS));
  while (!gate_.complete_through(needed)) {
    if (wake_.stopping() || Clock::now() > deadline) {
      const RegistryWaitBudget::Timeout timeout = budget_.timed_out();
      if (timeout.log) log_timeout(t, needed, timeout.give_up);
      return;
    }
    wake_.wait(std::chrono::milliseconds(1));  // frames and commands that woke us are taken by the loop after this tick
    drain();
  }
}

void RegistrySync::log_timeout(Tick t, Tick needed, bool give_up) const {
  log::warn("controller") << "tick " << t << ": the bridge's registry decisions reached tick "
                          << gate_.decided_through() << ", not " << needed << " (record #"
                          << gate_.received_sequence() << " of #" << gate_.needed_sequence() << " here), within "
                          << format_number(kRegistryWaitS) << " s (" << budget_.timeouts()
                          << " time(s)): going on without them" << (give_up ? " and no longer waiting for them" : "")
                          << "; this run is not reproducible tick for tick";
}

void RegistrySync::apply_due(Tick t) {
  const std::uint64_t late_before = delay_.late();
  for (const RegistryEntry& e : delay_.due(t))
    for (auto& r : robots_) r->core->registry(e);
  if (delay_.late() != late_before)
    log::warn("controller") << delay_.late() << " registry entr" << (delay_.late() == 1 ? "y" : "ies")
                            << " arrived after the tick they were due at (" << lockstep::kRegistryDelayTicks
                            << " ticks after the bridge's decision): this run is not reproducible tick for tick";
}

void RegistrySync::new_run() {
  delay_.reset();
  gate_.reset();
  budget_.new_run();
}

std::string RegistrySync::wait_summary() const {
  if (budget_.waits() == 0) return {};
  return " (waited for the bridge's registry decisions at " + std::to_string(budget_.waits()) + " tick(s), " +
         std::to_string(budget_.timeouts()) + " timed out)";
}

}  // namespace usar::controller
